// Verification of the axisymmetric model against the reference paper (Hu, Salsac &
// Barthes-Biesel 2012, section 3.1), a rigid-sphere result, and its own consistency
// (pore and entrance scenes; Ca_max on both sides; the explicit stability limit).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "axisym/model.hpp"
#include "axisym/run.hpp"
#include "common/physics/quadrature.hpp"
#include "common/run/steady_drive.hpp"
#include "tests/support/support.hpp"

using namespace capsule;
using capsule::testing::CsvTable;
using capsule::testing::read_reference_table;
using std::numbers::pi;

namespace {

common::Scene reference_case(int mesh) {
  common::Scene s;  // defaults: pore scene, circle, a/R = 1.1, Ca = 0.05, neo-Hookean
  s.mesh = mesh;
  s.quiet = true;
  return s;
}

}  // namespace

TEST(AxisymReference, CompressionZoneOfFigure6) {
  // Section 3.1 (data/fig6_compression_zone.csv): the zone where tau2 < 0 in theta/pi and
  // in z. The paper gives two digits: 0.03 on theta/pi, 0.05 R on z.
  const CsvTable zone = read_reference_table("fig6_compression_zone.csv");
  common::Scene s = reference_case(3);
  ASSERT_EQ(s.size_ratio, zone.number("size_ratio", 0));
  ASSERT_EQ(s.ca, zone.number("ca", 0));
  const common::RunResult r = axisym::run(s);
  ASSERT_EQ(r.outcome, common::Outcome::Steady);
  ASSERT_EQ(r.metrics.compression_theta.size(), 1u);
  EXPECT_NEAR(r.metrics.compression_theta[0].lo, zone.number("theta_over_pi_lo", 0), 0.03);
  EXPECT_NEAR(r.metrics.compression_theta[0].hi, zone.number("theta_over_pi_hi", 0), 0.03);
  EXPECT_NEAR(r.metrics.compression_z[0].lo, zone.number("z_lo", 0), 0.05);
  EXPECT_NEAR(r.metrics.compression_z[0].hi, zone.number("z_hi", 0), 0.05);
  EXPECT_NEAR(r.volume, 1.0, 1e-3);
  // A parachute: the axial length is shorter than the length (section 4.3).
  EXPECT_LT(r.metrics.axial_length, r.metrics.length - 0.1);
  EXPECT_GT(r.velocity, 1.0);  // a centred capsule outruns the mean flow
}

TEST(AxisymReference, EntranceReachesThePoreSteadyState) {
  // The steady shape does not depend on how the capsule got there: entering through the
  // hyperboloid as a sphere (lab frame) or starting pre-deformed in the tube (eq. 2.18).
  const common::RunResult pore = axisym::run(reference_case(3));
  common::Scene s = reference_case(3);
  s.scene = common::SceneKind::Entrance;
  const common::RunResult ent = axisym::run(s);
  ASSERT_EQ(pore.outcome, common::Outcome::Steady);
  ASSERT_EQ(ent.outcome, common::Outcome::Steady);
  EXPECT_NEAR(ent.metrics.length / pore.metrics.length, 1.0, 5e-3);
  EXPECT_NEAR(ent.metrics.axial_length / pore.metrics.axial_length, 1.0, 5e-3);
  EXPECT_NEAR(ent.velocity / pore.velocity, 1.0, 5e-3);
  EXPECT_NEAR(ent.volume, 1.0, 1e-3);
}

TEST(AxisymReference, NearRigidCapsuleMovesLikeARigidSphere) {
  // Haberman & Sayre (1958), as quoted by Deen (1987) (data/haberman_sayre.csv): a freely
  // suspended sphere on the tube axis moves at
  //   U / U_max = (1 - 2/3 l^2 - 0.20217 l^5) / (1 - 0.75851 l^5),  l = a/R, U_max = 2V.
  // The fit is a reflection expansion truncated at l^5: its own error grows like l^6, so
  // the tolerance is 0.3 % at l = 0.3 and 1.5 % at l = 0.5.
  const CsvTable hs = read_reference_table("haberman_sayre.csv");
  auto rigid_sphere_velocity = [&hs](double l) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < hs.rows(); ++i) {
      const double p = std::pow(l, hs.number("power", i));
      num += hs.number("numerator", i) * p, den += hs.number("denominator", i) * p;
    }
    return 2.0 * num / den;
  };
  for (const auto& [lambda, tol] : {std::pair{0.3, 3e-3}, std::pair{0.5, 1.5e-2}}) {
    common::Scene s = reference_case(3);
    s.size_ratio = lambda;
    s.ca = 0.002;
    const common::RunResult r = axisym::run(s);
    ASSERT_EQ(r.outcome, common::Outcome::Steady) << lambda;
    EXPECT_NEAR(r.velocity / rigid_sphere_velocity(lambda), 1.0, tol) << lambda;
    if (lambda < 0.4) {
      EXPECT_NEAR(r.metrics.length / (2 * lambda), 1.0, 5e-3) << "nearly undeformed";
    } else {
      // The membrane without bending stiffness is compressed at the rear, and there it caves
      // in (t = 1.5-3; L_a 3.3 % short at level 3, 3.1 % at level 4): the sphere is no steady
      // state of the model, only a plateau the criterion alone took for one at t = 1.1. The
      // velocity stays the rigid sphere's.
      EXPECT_LT(r.metrics.axial_length / (2 * lambda), 0.98) << "rear caved in";
      EXPECT_GT(r.time, 2.0);
    }
  }
}

TEST(AxisymReference, SteadyBelowCaMaxElongatingAbove) {
  // Section 3.1 and 4.2: Ca = 0.05 is steady at a/R = 1.1; Ca = 0.07 already exceeds the
  // 3D Ca_max, and the axisymmetric bound is about 10 % lower, so 0.075 elongates.
  common::Scene s = reference_case(3);
  s.ca = 0.05;
  EXPECT_EQ(axisym::run(s).outcome, common::Outcome::Steady);
  s.ca = 0.075;
  const common::RunResult r = axisym::run(s);
  EXPECT_EQ(r.outcome, common::Outcome::ContinuousElongation);
  EXPECT_GT(r.metrics.length, 3.5);
}

TEST(AxisymReference, ExplicitStepAboveStabilityLimitDiverges) {
  // Eq. (2.17): explicit stepping is stable for V dt / ell < O(dh Ca). The run reports
  // `diverged` and keeps no non-finite number.
  common::Scene s = reference_case(2);
  s.t_end = 1.0;
  s.dt = 0.02;
  const common::RunResult bad = axisym::run(s);
  EXPECT_EQ(bad.outcome, common::Outcome::Diverged);
  for (double v : bad.history.length) EXPECT_TRUE(std::isfinite(v));
  s.dt = 0.004;
  const common::RunResult good = axisym::run(s);
  EXPECT_EQ(good.outcome, common::Outcome::TimeLimit);
  EXPECT_NEAR(good.volume, 1.0, 1e-3);
}

TEST(AxisymEntrance, UndisturbedFlowConservesFluxAndBecomesPoiseuille) {
  axisym::ModelOptions o;
  o.scene = axisym::SceneKind::Entrance;
  o.elements = 32;
  const axisym::Model m(o);
  const common::Rule1D& g = common::gauss_legendre(24);
  for (double z : {-3.0, -1.0, 0.0, 2.0, 6.0}) {
    const double rw = m.wall_radius(z);
    double flux = 0.0;
    for (int k = 0; k < g.size(); ++k) {
      const double s = rw * g.x[k];
      double vx, vs;
      m.undisturbed(z, s, vx, vs);
      flux += g.w[k] * rw * 2 * pi * s * vx;
    }
    EXPECT_NEAR(flux / pi, 1.0, 2e-3) << "z = " << z;
  }
  for (double s : {0.0, 0.3, 0.6, 0.9}) {
    double vx, vs;
    m.undisturbed(6.0, s, vx, vs);
    EXPECT_NEAR(vx, 2 * (1 - s * s), 5e-3) << s;
    EXPECT_NEAR(vs, 0.0, 5e-3) << s;
  }
}

TEST(AxisymExtension, SmallCaDeformationIsLinearInCa) {
  // Unbounded extension, small deformation: D = (L - B)/(L + B) grows linearly with Ca,
  // so halving Ca halves D (to O(Ca^2)).
  auto deformation = [](double ca) {
    common::Scene s;
    s.scene = common::SceneKind::Extension;
    s.ca = ca;
    s.mesh = 2;
    s.quiet = true;
    const common::RunResult r = axisym::run(s);
    EXPECT_EQ(r.outcome, common::Outcome::Steady);
    double b = 0;
    for (double y : r.profile.y) b = std::max(b, y);
    return (r.metrics.length - 2 * b) / (r.metrics.length + 2 * b);
  };
  const double d1 = deformation(0.004), d2 = deformation(0.002);
  EXPECT_GT(d1, 0.0);
  EXPECT_NEAR(d1 / d2, 2.0, 0.05);
}

TEST(AxisymSteady, ShapeCriterionStopsWhereTheLongRunArrives) {
  // Small Ca, where the whole deformation is small: the paper's area criterion stops
  // a/R = 0.7 early, with L_a several per cent above its t = 30 value. The default (shape)
  // criterion must give L, L_a, v within 0.1 % of the t = 30 run (data/long_runs.csv),
  // with the residual it reports below its tolerance.
  const CsvTable t = read_reference_table("long_runs.csv");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text("model", i) != "axisym") continue;
    common::Scene s;
    s.mesh = static_cast<int>(t.number("mesh", i));
    s.size_ratio = t.number("size_ratio", i);
    s.ca = t.number("ca", i);
    s.quiet = true;
    const common::RunResult r = axisym::run(s);
    ASSERT_EQ(r.outcome, common::Outcome::Steady) << s.size_ratio;
    EXPECT_LT(r.steady_residual, common::steady_tolerance(s));
    EXPECT_NEAR(r.metrics.length / t.number("length", i), 1.0, 1e-3) << s.size_ratio;
    EXPECT_NEAR(r.metrics.axial_length / t.number("axial_length", i), 1.0, 1e-3) << s.size_ratio;
    EXPECT_NEAR(r.velocity / t.number("velocity", i), 1.0, 1e-3) << s.size_ratio;
    // Each verdict is checked by a steady solve from the state (level 4, a/R 0.6, Ca 0.002:
    // the criterion alone stopped at t = 5.9 on a plateau the flow leaves, L_a 0.47 % off).
    ASSERT_TRUE(r.steady_check.has_value());
    EXPECT_TRUE(r.steady_check->confirmed) << r.steady_check->note;
    EXPECT_LT(std::abs(r.steady_check->change_axial_length), common::kSteadyChange);

    // The paper's criterion, kept as an option, first says steady earlier and further off (by
    // per cents at a/R = 0.7; the Ca 0.01 rows); the check holds such a verdict until the
    // steady solve confirms it, so that the run ends as near the long run as the default.
    if (s.ca != 0.01) continue;
    s.steady_criterion = common::SteadyCriterion::Area;
    const common::RunResult area = axisym::run(s);
    ASSERT_EQ(area.outcome, common::Outcome::Steady);
    const double la = t.number("axial_length", i);
    EXPECT_NEAR(area.metrics.axial_length / la, 1.0, 1e-3) << s.size_ratio;
    if (s.size_ratio < 0.8) {
      ASSERT_TRUE(area.steady_check.has_value());
      ASSERT_FALSE(area.steady_check->rejected_at.empty());
      const double first = area.steady_check->rejected_at.front();
      EXPECT_LT(first, r.time);
      const common::History& h = area.history;
      const std::size_t k = std::lower_bound(h.t.begin(), h.t.end(), first - 1e-9) - h.t.begin();
      ASSERT_LT(k, h.t.size());
      EXPECT_GT(h.axial_length[k] / la - 1.0, 0.01);
    }
  }
}

TEST(AxisymSteady, CoarseMeshConservesVolume) {
  // Level 1 (16 elements) leaks volume unless the model removes the net flux of its node
  // velocities; a leaking capsule has no steady state.
  common::Scene s;
  s.mesh = 1;
  s.t_end = 20.0;
  s.steady_tol = 1e-9;  // run to t_end
  s.quiet = true;
  const common::RunResult r = axisym::run(s);
  EXPECT_EQ(r.outcome, common::Outcome::TimeLimit);
  EXPECT_NEAR(r.volume, 1.0, 1e-4);
  common::Scene d = s;
  d.steady_tol = 0.0;
  const common::RunResult steady = axisym::run(d);
  EXPECT_EQ(steady.outcome, common::Outcome::Steady);
  EXPECT_NEAR(steady.metrics.length / r.metrics.length, 1.0, 1e-3);
}
