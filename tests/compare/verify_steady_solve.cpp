// `capsule run --steady` (common/solvers/steady_solve.hpp): the steady shape solved for
// directly must be the one time stepping reaches (the t = 30 states of data/long_runs.csv),
// verified by its stability check and verification run; an equilibrium time stepping leaves
// (the axisymmetric branch just past its fold, Ca_max) must not be reported as the answer. The
// stability check's Davidson finds the rightmost eigenvalue the Arnoldi over GMRES solves does.

#include <gtest/gtest.h>

#include "axisym/run.hpp"
#include "common/solvers/steady_solve.hpp"
#include "compare/pairing/first_guess.hpp"
#include "tests/oracles/kinsol_branch.hpp"
#include "tests/support/support.hpp"
#include "threed/run.hpp"

using namespace capsule;
using capsule::testing::CsvTable;
using capsule::testing::read_reference_table;

namespace {

common::Scene long_run_scene(const CsvTable& t, std::size_t i) {
  common::Scene s;
  s.model = t.text("model", i) == "3d" ? common::ModelKind::ThreeD : common::ModelKind::Axisym;
  s.mesh = static_cast<int>(t.number("mesh", i));
  s.size_ratio = t.number("size_ratio", i);
  s.ca = t.number("ca", i);
  s.threads = 2;
  s.steady_solve = true;
  s.quiet = true;
  return s;
}

void expect_verified(const common::RunResult& r) {
  ASSERT_EQ(r.outcome, common::Outcome::Steady) << r.note;
  ASSERT_TRUE(r.steady_solve.has_value());
  const common::SteadySolveReport& p = *r.steady_solve;
  EXPECT_TRUE(p.solve.converged);
  EXPECT_LT(p.solve.residual, 1e-6);
  EXPECT_LT(p.solve.stability.rightmost, 0.0);
  EXPECT_TRUE(p.stable);
  EXPECT_EQ(p.verification, "steady");
}

}  // namespace

TEST(SteadySolve, AxisymEqualsTheLongRun) {
  // a/R = 0.7 and 0.9, Ca = 0.01 (first guess: BDF to t = 2).
  const CsvTable t = read_reference_table("long_runs.csv");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text("model", i) != "axisym") continue;
    const common::Scene s = long_run_scene(t, i);
    const common::RunResult r = axisym::run(s);
    expect_verified(r);
    // The long run is itself known only to its rerun spread: a compressed rear amplifies
    // rounding (the spread, 0 where reruns match, is measured in the table).
    const double tol = 2e-4 + t.number("rerun_spread", i);
    EXPECT_NEAR(r.metrics.length / t.number("length", i), 1.0, tol) << s.size_ratio;
    EXPECT_NEAR(r.metrics.axial_length / t.number("axial_length", i), 1.0, tol) << s.size_ratio;
    EXPECT_NEAR(r.velocity / t.number("velocity", i), 1.0, 2e-4) << s.size_ratio;
  }
}

TEST(SteadySolve, ThreeDFromTheAxisymmetricShapeEqualsTheLongRun) {
  // 3D level 2, a/R = 0.8, Ca = 0.02 (no compression zone), first guess the axisymmetric
  // steady shape mapped onto the 3D mesh. L and L_a are held more loosely than v: they are
  // read off the yz cut of the mesh, which moves by about 1e-3 from one sample to the next of
  // a steady run.
  const CsvTable t = read_reference_table("long_runs.csv");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text("model", i) != "3d") continue;
    const common::Scene s = long_run_scene(t, i);
    const compare::FirstGuess g = compare::axisym_first_guess(s);
    ASSERT_FALSE(g.state.empty());
    common::RunControl c;
    c.first_guess = g.state;
    c.first_guess_name = g.name;
    const common::RunResult r = threed::run(s, c);
    expect_verified(r);
    EXPECT_EQ(r.steady_solve->first_guess, g.name);
    EXPECT_NEAR(r.metrics.length / t.number("length", i), 1.0, 2e-3);
    EXPECT_NEAR(r.metrics.axial_length / t.number("axial_length", i), 1.0, 2e-3);
    EXPECT_NEAR(r.velocity / t.number("velocity", i), 1.0, 1e-4);
    // The Davidson check (the default) against the Arnoldi over GMRES solves (its fallback).
    const common::SteadyStability& d = r.steady_solve->solve.stability;
    const common::SteadyStability a =
        threed::steady_stability(s, r.steady_solve->solve.state, common::StabilityMethod::Arnoldi);
    EXPECT_EQ(d.note.find("the 2 rightmost eigenvalues of the exact Jacobian (Davidson"), 0u)
        << d.note;
    EXPECT_NEAR(d.rightmost, a.rightmost, 5e-3) << d.note << " / " << a.note;
  }
}

TEST(SteadySolve, UnstableEquilibriumIsNotTheAnswer) {
  // The axisymmetric steady branch of the reference case (level 3, a/R = 1.1) folds at
  // Ca_max (a saddle-node: the least stable pair of eigenvalues merges on the real axis and
  // crosses zero there). Started just past the fold, the solve lands on that equilibrium, must
  // call it unstable and go on (time stepping, then the solve from there) to the stable,
  // verified shape the flow reaches, away from it; the same from its default first guess (BDF
  // to t = 2). That shape is a longer one, not the lower branch's: the branch turns again just
  // below Ca_max and is stable beyond, so that there two stable steady shapes coexist.
  common::Scene s;
  s.quiet = true;
  axisym::kinsol::BranchOptions o;
  o.ca_start = 0.055;
  o.points_after_fold = 1;
  const axisym::kinsol::Branch b = axisym::kinsol::steady_branch(s, o);
  ASSERT_TRUE(b.fold_found);
  std::size_t k = 1;
  while (k < b.points.size() && b.points[k].ca >= b.points[k - 1].ca) ++k;
  ASSERT_LT(k, b.points.size()) << "no point past the fold";
  const axisym::kinsol::SteadyPoint& upper = b.points[k];
  s.ca = upper.ca;
  s.steady_solve = true;
  common::RunControl c;
  c.first_guess = upper.state;
  c.first_guess_name = "the branch just past its fold";
  const common::RunResult r = axisym::run(s, c);
  ASSERT_TRUE(r.steady_solve.has_value());
  EXPECT_NE(r.steady_solve->first_guess.find("an equilibrium time stepping leaves"),
            std::string::npos)
      << r.steady_solve->first_guess;
  expect_verified(r);
  EXPECT_GT(std::abs(r.metrics.length - upper.length), 0.02);
  // The unstable equilibrium itself, checked directly.
  const common::SteadyStability d = axisym::steady_stability(s, upper.state);
  EXPECT_GT(d.rightmost, 0.05);
  EXPECT_NEAR(d.rightmost,
              axisym::steady_stability(s, upper.state, common::StabilityMethod::Arnoldi).rightmost,
              5e-3);

  const common::RunResult other = axisym::run(s);
  expect_verified(other);
  EXPECT_GT(std::abs(other.metrics.length - upper.length), 0.02);
}
