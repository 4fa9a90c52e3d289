// capsule infer against the model itself (issue 12 item 4): a circular-pore run off the
// database grid, fed to the inversion as measurements, must come back as its own a/ell and
// Ca inside the reported interval, from the shipped database (interpolated) and from the
// axisymmetric model solved directly.

#include <gtest/gtest.h>

#include <memory>

#include "axisym/run.hpp"
#include "compare/inverse/infer.hpp"

using namespace capsule;
using namespace capsule::compare;

namespace {

const std::filesystem::path kDatabase =
    std::filesystem::path(CAPSULE_DATA_DIR) / "circle_pore" / "database.csv";

// The steady metrics of the axisymmetric model at (a, Ca) and `level`: the "measurement".
InferInput measured_run(double a, double ca, int level) {
  common::Scene s;
  s.size_ratio = a, s.ca = ca, s.mesh = level, s.steady_solve = true, s.quiet = true;
  const common::RunResult r = axisym::run(s);
  EXPECT_EQ(r.outcome, common::Outcome::Steady);
  InferInput in;
  in.metric[kLength] = {r.metrics.length, 0.01};
  in.metric[kApparentSize] = {r.metrics.apparent_size_ratio, 0.005};
  return in;
}

}  // namespace

TEST(InferCircle, RunOffTheGridComesBackInsideTheInterval) {
  // Between the grid's a/ell (0.95, 1.0) and Ca (0.04, 0.05).
  const double a = 0.97, ca = 0.045;
  const InferInput in = measured_run(a, ca, 3);  // the database's level
  auto db = std::make_shared<DatabaseModel>(kDatabase);
  const InferResult from_table = infer(*db, in);
  ASSERT_EQ(from_table.status, "ok") << from_table.message;
  EXPECT_LT(std::abs(from_table.a - a), from_table.a_error);
  EXPECT_LT(std::abs(from_table.ca - ca), from_table.ca_error);

  // Solved directly, the model at level 2 fitting a level-2 run of its own (a fit of the model
  // to itself, so the level is free: the coarser one solves several times faster).
  common::Scene base;
  base.mesh = 2;
  AxisymModel solved(base, db);
  const InferResult direct = infer(solved, measured_run(a, ca, 2));
  ASSERT_EQ(direct.status, "ok") << direct.message;
  // Solved directly the answer is the run's own, to the fit's tolerance.
  EXPECT_NEAR(direct.a, a, 1e-3);
  EXPECT_NEAR(direct.ca, ca, 0.01 * ca);
  EXPECT_LT(direct.evaluations, 60);
}

// Issue 29: `infer --pore circle --mesh 1 --length 2.5 --apparent-size 1.4` ran for minutes
// with no output. The direct fit has a budget of solves: spent, the answer is no_solution
// and says so (here a budget of 5, where the fit of a level-2 run to itself takes more).
TEST(InferCircle, TheDirectFitEndsAtItsBudgetWithNoSolution) {
  common::Scene base;
  base.mesh = 2;
  AxisymModel solved(base, std::make_shared<DatabaseModel>(kDatabase), 5);
  const InferResult r = infer(solved, measured_run(0.97, 0.045, 2));
  EXPECT_EQ(r.status, "no_solution");
  EXPECT_NE(r.message.find("budget"), std::string::npos) << r.message;
  EXPECT_LE(r.evaluations, 5);
}
