// Where the time stepping after a failed steady solve starts (common/solvers/steady_solve.hpp,
// drive_scene): at a first guess that is a state of the flow (a coarser mesh's verified
// steady shape), else at the model's initial state. A relaxation toy, y' = c - y, whose steady
// solve always fails (it has no steady drift), so that the fallback always runs. And, with a
// drift, that the verification run after a converged solve starts from the solve's Jacobian.
#include <gtest/gtest.h>

#include <cmath>

#include "common/run/steady_drive.hpp"
#include "tests/support/relaxation_toy.hpp"

namespace {

using namespace capsule;

// What the two toys share: three unknowns, y[0] as the "length", a count of evaluations.
class Toy : public common::Dynamics {
 public:
  int state_size() const override { return 3; }
  std::optional<common::SampleValues> sample(const double* y) override {
    return common::SampleValues{1.0, 1.0, y[0], y[0], 0.0, 0.0};
  }
  long rhs_evaluations() const override { return rhs_; }
  double normal_velocity(const double*, const double* ydot) override {
    return std::max({std::abs(ydot[0]), std::abs(ydot[1]), std::abs(ydot[2])});
  }

 protected:
  long rhs_ = 0;
};

class Relaxation final : public Toy {
 public:
  std::vector<double> initial_state() const override { return {0.0, 0.0, 0.0}; }
  bool rhs(const double* y, double* ydot) override {
    ++rhs_;
    for (int i = 0; i < 3; ++i) ydot[i] = 1.0 + i - y[i];
    return true;
  }
  bool jacobian(const double*, double* jac) override {
    for (int k = 0; k < 9; ++k) jac[k] = k % 4 == 0 ? -1.0 : 0.0;  // column-major -I
    return true;
  }
};

common::DriverResult fallback(bool guess_is_flow_state) {
  Relaxation m;
  common::Integration how;
  how.t_end = 40.0;
  common::RunControl c;
  c.first_guess = {5.0, 5.0, 5.0};
  c.first_guess_name = "a coarser mesh's steady shape";
  c.first_guess_is_flow_state = guess_is_flow_state;
  common::Scene s;
  s.steady_solve = true;
  std::optional<common::SteadySolveReport> report;
  common::DriverResult d = common::drive_scene(m, how, c, s, nullptr, report);
  EXPECT_TRUE(report.has_value() && !report->solve.converged);
  return d;
}

}  // namespace

TEST(SteadyFallback, TimeSteppingStartsAtAFirstGuessThatIsAFlowState) {
  const common::DriverResult d = fallback(true);
  ASSERT_FALSE(d.history.length.empty());
  EXPECT_DOUBLE_EQ(d.history.length.front(), 5.0);  // the guess, not the initial 0
  EXPECT_EQ(d.outcome, common::Outcome::Steady);
  EXPECT_NEAR(d.history.length.back(), 1.0, 1e-3);  // and the flow's steady state after all
  EXPECT_NE(d.note.find("time stepping from it"), std::string::npos) << d.note;
}

TEST(SteadyFallback, OtherwiseAtTheInitialState) {
  const common::DriverResult d = fallback(false);
  ASSERT_FALSE(d.history.length.empty());
  EXPECT_DOUBLE_EQ(d.history.length.front(), 0.0);
  EXPECT_NEAR(d.history.length.back(), 1.0, 1e-3);
  EXPECT_EQ(d.note.find("time stepping from it"), std::string::npos) << d.note;
}

namespace {

// Never steady: a rotation y0' = y1, y1' = -y0 (z fixed) keeps its speed.
class Rotation final : public Toy {
 public:
  std::vector<double> initial_state() const override { return {1.0, 0.0, 0.0}; }
  bool rhs(const double* y, double* ydot) override {
    ++rhs_;
    ydot[0] = y[1], ydot[1] = -y[0], ydot[2] = 0.0;
    return true;
  }
  bool jacobian(const double*, double* jac) override {
    std::fill(jac, jac + 9, 0.0);
    jac[3] = 1.0, jac[1] = -1.0;  // column-major: d y0'/d y1 = 1, d y1'/d y0 = -1
    return true;
  }
  double normal_velocity(const double* y, const double*) override { return std::hypot(y[0], y[1]); }
};

}  // namespace

TEST(SteadyFallback, ARunThatReachedTheTimeLimitIsNotRunAgain) {
  common::Integration how;
  how.t_end = 5.0;
  common::RunControl c;
  common::Scene s;
  Rotation plain;
  const common::DriverResult once = common::drive(plain, how, c, "{}");
  ASSERT_EQ(once.outcome, common::Outcome::TimeLimit);
  Rotation m;
  c.first_guess = {0.0, 1.0, 0.0};
  c.first_guess_name = "a coarser mesh's steady shape";
  c.first_guess_is_flow_state = true;
  s.steady_solve = true;
  std::optional<common::SteadySolveReport> report;
  const common::DriverResult d = common::drive_scene(m, how, c, s, nullptr, report);
  EXPECT_EQ(d.outcome, common::Outcome::TimeLimit);
  // The fallback's time stepping to t_end once (the same work as the plain run, plus the
  // failed solves' few evaluations), not a second time to the same end.
  EXPECT_LT(m.rhs_evaluations(), 1.5 * plain.rhs_evaluations());
}

namespace {

// The relaxation toy with y_i' = (1 + 0.5 i) (1 + i - y_i) from 0.
capsule::testing::LinearRelaxation solvable() {
  return capsule::testing::LinearRelaxation(1.0, 0.5, 1.0, 0.0);
}

}  // namespace

TEST(SteadyFallback, TheVerificationRunStartsFromTheSolvesJacobian) {
  capsule::testing::LinearRelaxation m = solvable();
  common::Integration how;
  how.t_end = 40.0;
  common::RunControl c;
  c.first_guess.assign(capsule::testing::LinearRelaxation::n, 5.0);
  common::SteadySolveReport report;
  const common::DriverResult d =
      common::steady_drive(m, how, c, "{}", c.first_guess, "a guess", report);
  ASSERT_TRUE(report.solve.converged) << report.solve.note;
  EXPECT_EQ(d.outcome, common::Outcome::Steady) << d.note;
  EXPECT_TRUE(report.stable);
  // The integrator asked for a Jacobian at its first step and got the solve's: the model
  // evaluated only the solve's own (in 3D each one is dear).
  EXPECT_GE(d.jacobian_evaluations, 1);
  EXPECT_EQ(report.verification_jacobians, d.jacobian_evaluations - 1);
  EXPECT_EQ(m.jacobians, report.solve.jacobians + report.verification_jacobians);
  EXPECT_EQ(report.verification_jacobians, 0);  // a linear toy needs no second one
  EXPECT_GE(report.verification_factorizations, 1);
}

// Where time stepping does not fit in memory (3D level 4), `--steady` is the solve from the
// given guess and its stability check: no verification run, nothing to fall back on, and
// summary.json says it was not verified.
TEST(SteadyFallback, WithoutTimeSteppingTheSolveIsStableButNotVerified) {
  capsule::testing::LinearRelaxation m = solvable();
  common::Integration how;
  how.t_end = 40.0;
  common::RunControl c;
  c.time_stepping = false;
  common::Scene s;
  s.steady_solve = true;
  std::optional<common::SteadySolveReport> report;
  const common::DriverResult none = common::drive_scene(m, how, c, s, nullptr, report);
  EXPECT_EQ(none.outcome, common::Outcome::Diverged);  // no guess, and no run to make one
  EXPECT_LE(m.rhs_evaluations(), 1);                   // the one sample of the state it reports
  c.first_guess.assign(capsule::testing::LinearRelaxation::n, 5.0);
  const common::DriverResult d = common::drive_scene(m, how, c, s, nullptr, report);
  ASSERT_TRUE(report->solve.converged) << report->solve.note;
  EXPECT_EQ(d.outcome, common::Outcome::Steady) << d.note;
  EXPECT_LT(report->solve.stability.rightmost, 0.0);
  EXPECT_FALSE(report->stable);
  EXPECT_EQ(report->verification, "not run");
  EXPECT_EQ(d.linear_setups, 0);  // no BDF step was taken
  for (int i = 0; i < capsule::testing::LinearRelaxation::n; ++i)
    EXPECT_NEAR(d.state[i], 1.0 + i, 1e-6);
}

namespace {

// y_i' = -cbrt(y_i - c_i): G has a cusp at its zero, and Newton from near it overshoots
// twofold (e -> -2 e). Pseudo-transient continuation from e = 0.01 settles on the two-cycle
// e -> -e with a residual that rises to it: the solve wanders without a new lowest residual
// (as the 3D tension-field membrane whose load kinks at the scale of the steps), while time
// stepping reaches c_i in finite time.
class Cusp final : public Toy {
 public:
  std::vector<double> initial_state() const override { return {0.0, 0.0, 0.0}; }
  bool rhs(const double* y, double* ydot) override {
    ++rhs_;
    for (int i = 0; i < 3; ++i) ydot[i] = -std::cbrt(y[i] - 1.0 - i);
    return true;
  }
  bool jacobian(const double* y, double* jac) override {
    std::fill(jac, jac + 9, 0.0);
    for (int i = 0; i < 3; ++i)
      jac[4 * i] = -1.0 / (3.0 * std::pow(std::max(std::abs(y[i] - 1.0 - i), 1e-12), 2.0 / 3.0));
    return true;
  }
  bool steady_drift(const double*, double* drift) override {
    std::fill_n(drift, 3, 0.0);
    return true;
  }
  bool steady_drift_jacobian(const double*, Eigen::MatrixXd& u, Eigen::MatrixXd& v) override {
    u = Eigen::MatrixXd::Zero(3, 1), v = Eigen::MatrixXd::Zero(1, 3);
    return true;
  }
};

}  // namespace

// A solve that wandered is not tried again from the time-stepped state (it would wander
// as well): time stepping from its lowest iterate to the run's criterion is the outcome.
TEST(SteadyFallback, AfterASolveThatWanderedOnlyTimeStepping) {
  Cusp m;
  common::Integration how;
  how.t_end = 40.0;
  common::RunControl c;
  c.criteria.steady_tol = 1e-2;
  c.first_guess = {1.01, 2.01, 3.01};
  c.first_guess_name = "a coarser mesh's steady shape";
  c.first_guess_is_flow_state = true;
  int solves = 0;
  c.progress = [&](const std::string& line) {
    if (line.rfind("steady: step 0,", 0) == 0) ++solves;
  };
  common::Scene s;
  s.steady_solve = true;
  std::optional<common::SteadySolveReport> report;
  const common::DriverResult d = common::drive_scene(m, how, c, s, nullptr, report);
  ASSERT_TRUE(report.has_value());
  EXPECT_FALSE(report->solve.converged);
  EXPECT_TRUE(report->solve.cycled) << report->solve.note;
  EXPECT_EQ(solves, 1);
  ASSERT_FALSE(d.history.length.empty());
  EXPECT_DOUBLE_EQ(d.history.length.front(), 1.01);  // the lowest iterate: the guess itself
  EXPECT_EQ(d.outcome, common::Outcome::Steady) << d.note;
  EXPECT_NEAR(d.history.length.back(), 1.0, 1e-5);
  EXPECT_NE(d.note.find("lowest iterate"), std::string::npos) << d.note;
}

// Where the lowest iterate already moves slower than a third of the run's criterion, a
// threefold rise from it ends the solve at once, not kNoProgressSteps later.
TEST(SteadyFallback, ASolveStopsAtTheFirstRiseFromANearlySteadyIterate) {
  for (const double tol : {1e-2, 1.0}) {
    Cusp m;
    common::Integration how;
    how.t_end = 40.0;
    common::RunControl c;
    c.criteria.steady_tol = tol;  // the guess moves at 0.2: settled only for the second
    c.first_guess = {1.01, 2.01, 3.01};
    c.first_guess_name = "a coarser mesh's steady shape";
    c.first_guess_is_flow_state = true;
    int last_step = 0;
    c.progress = [&](const std::string& line) {
      if (line.rfind("steady: step ", 0) == 0) last_step = std::stoi(line.substr(13));
    };
    common::Scene s;
    s.steady_solve = true;
    std::optional<common::SteadySolveReport> report;
    const common::DriverResult d = common::drive_scene(m, how, c, s, nullptr, report);
    ASSERT_TRUE(report.has_value());
    EXPECT_TRUE(report->solve.cycled) << report->solve.note;
    EXPECT_EQ(d.outcome, common::Outcome::Steady) << d.note;
    if (tol < 0.1)
      EXPECT_GE(last_step, 12) << "tolerance " << tol;  // the twelve steps without a new lowest
    else
      EXPECT_LT(last_step, 12) << "tolerance " << tol;  // threefold by step 8
  }
}

namespace {

// The relaxation toy from (1, 2, 3) to itself, with a "volume" y0 y1 y2 / 6 (1 at the start).
class Sized final : public Toy {
 public:
  std::vector<double> initial_state() const override { return {1.0, 2.0, 3.0}; }
  bool rhs(const double* y, double* ydot) override {
    ++rhs_;
    for (int i = 0; i < 3; ++i) ydot[i] = 1.0 + i - y[i];
    return true;
  }
  bool jacobian(const double*, double* jac) override {
    for (int k = 0; k < 9; ++k) jac[k] = k % 4 == 0 ? -1.0 : 0.0;
    return true;
  }
  std::optional<common::SampleValues> sample(const double* y) override {
    return common::SampleValues{1.0, y[0] * y[1] * y[2] / 6.0, y[0], y[0], 0.0, 0.0};
  }
};

}  // namespace

// A coarser mesh's shape is off in volume by its interpolation; time stepping conserves the
// volume it starts with, so the fallback starts from the guess scaled to the initial volume.
TEST(SteadyFallback, TimeSteppingStartsWithTheInitialVolume) {
  Sized m;
  common::Integration how;
  how.t_end = 40.0;
  common::RunControl c;
  c.first_guess = {2.0, 4.0, 6.0};  // volume 8
  c.first_guess_name = "a coarser mesh's steady shape";
  c.first_guess_is_flow_state = true;
  common::Scene s;
  s.steady_solve = true;
  std::optional<common::SteadySolveReport> report;
  const common::DriverResult d = common::drive_scene(m, how, c, s, nullptr, report);
  ASSERT_FALSE(d.history.volume.empty());
  EXPECT_NEAR(d.history.volume.front(), 1.0, 1e-12);
  EXPECT_NEAR(d.history.length.front(), 1.0, 1e-12);  // (2, 4, 6) halved
}
