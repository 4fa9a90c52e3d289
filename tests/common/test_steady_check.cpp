// The check of a time-stepped steady verdict (RunControl::confirm_steady, steady_check() of
// common/run/steady_drive.hpp): the shape criterion bounds the rate of change, the steady solve
// from the accepted state bounds the change still to come. A slow relaxation toy of 12
// unknowns, y_i' = r_i (c_i - y_i), the slowest rate 0.05, whose rate falls below the
// criterion's tolerance while the state is still 6e-3 from its fixed point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/run/steady_drive.hpp"
#include "tests/support/relaxation_toy.hpp"

namespace {

using namespace capsule;

// Slowest rate 0.2, 2 % short of the fixed point: an approach, not an elongation (L's rate
// stays below 0.01).
capsule::testing::LinearRelaxation slow() {
  return capsule::testing::LinearRelaxation(0.2, 0.02, 0.01, 0.98);
}

common::Integration to(double t_end) {
  common::Integration how;
  how.t_end = t_end;
  return how;
}

}  // namespace

TEST(SteadyCheck, TheCriterionAloneStopsWhileTheShapeIsStillMoving) {
  capsule::testing::LinearRelaxation m = slow();
  const common::DriverResult d = common::drive(m, to(300.0), {}, "{}");
  ASSERT_EQ(d.outcome, common::Outcome::Steady);
  // The rate 3e-4, the gap 1.5e-3.
  EXPECT_GT(std::abs(d.history.length.back() - 1.0), common::kSteadyChange);
  EXPECT_FALSE(d.steady_check.has_value());
}

TEST(SteadyCheck, TheSteadySolveHoldsTheVerdictUntilTheChangeToComeIsSmall) {
  capsule::testing::LinearRelaxation m = slow();
  common::RunControl c;
  c.confirm_steady = common::steady_check(m);
  const common::DriverResult d = common::drive(m, to(300.0), c, "{}");
  ASSERT_EQ(d.outcome, common::Outcome::Steady);
  ASSERT_TRUE(d.steady_check.has_value());
  const common::SteadyCheck& k = *d.steady_check;
  EXPECT_TRUE(k.confirmed) << k.note;
  ASSERT_GE(k.rejected_at.size(), 1u);
  EXPECT_EQ(k.attempts, static_cast<int>(k.rejected_at.size()) + 1);
  // The fixed point is y_i = c_i, c_0 = 1; what the check says is still to come is what is.
  const double gap = 1.0 / d.history.length.back() - 1.0;
  EXPECT_LT(std::abs(gap), common::kSteadyChange);
  EXPECT_NEAR(k.change_length, gap, 1e-6);
  EXPECT_NEAR(k.rightmost, -0.2, 1e-3);
  EXPECT_DOUBLE_EQ(k.t, d.time);
}

TEST(SteadyCheck, ARejectedVerdictIsHeardAgainAfterOneTwoFourEightWindowsThenStands) {
  capsule::testing::LinearRelaxation m = slow();
  common::RunControl c;
  c.confirm_steady = [](const std::vector<double>&, double t) {
    common::SteadyCheck k;
    k.t = t;
    k.note = "never";
    return k;
  };
  const common::DriverResult d = common::drive(m, to(300.0), c, "{}");
  ASSERT_EQ(d.outcome, common::Outcome::Steady);
  ASSERT_TRUE(d.steady_check.has_value());
  const common::SteadyCheck& k = *d.steady_check;
  EXPECT_EQ(k.attempts, c.max_steady_checks);
  EXPECT_FALSE(k.confirmed);
  EXPECT_EQ(k.note.find("not confirmed in 5 checks"), 0u) << k.note;
  const std::vector<double>& at = k.rejected_at;
  ASSERT_EQ(at.size(), 4u);
  ASSERT_EQ(k.rejected_why.size(), 4u);
  EXPECT_EQ(k.rejected_why[0], "never");
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(at[i] - at[i - 1], std::ldexp(1.0, i - 1), 1e-9);
  EXPECT_NEAR(d.time - at[3], 8.0, 1e-9);
}
