#include "common/run/steady_drive.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "common/solvers/steady_residual.hpp"

namespace capsule::common {

namespace {

using Clock = std::chrono::steady_clock;
using Eigen::VectorXd;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

namespace {

// The model from another initial state (the verification run starts at the solution). The
// integrator's first Jacobian may be one the solve already has (`first_jacobian`, from a
// state near y0): the Newton iteration of a BDF step needs only an approximate Jacobian, and
// its error control does not depend on it.
class StartingAt final : public Dynamics {
 public:
  StartingAt(Dynamics& m, std::vector<double> y0,
             std::shared_ptr<const Eigen::MatrixXf> first_jacobian = nullptr)
      : m_(m), y0_(std::move(y0)), first_jacobian_(std::move(first_jacobian)) {
    const int n = m_.state_size();
    if (first_jacobian_ && (first_jacobian_->rows() != n || first_jacobian_->cols() != n))
      first_jacobian_.reset();
  }
  int state_size() const override { return m_.state_size(); }
  std::vector<double> initial_state() const override { return y0_; }
  bool rhs(const double* y, double* ydot) override { return m_.rhs(y, ydot); }
  bool jacobian(const double* y, double* jac) override {
    if (!first_jacobian_) return m_.jacobian(y, jac);
    const Eigen::Index n = first_jacobian_->rows();
    Eigen::Map<Eigen::MatrixXd>(jac, n, n) = first_jacobian_->cast<double>();
    first_jacobian_.reset();
    handed_over_ = true;
    return true;
  }
  /// Whether the integrator's first Jacobian was the one handed over.
  bool handed_over() const { return handed_over_; }
  std::optional<SampleValues> sample(const double* y) override { return m_.sample(y); }
  double normal_velocity(const double* y, const double* ydot) override {
    return m_.normal_velocity(y, ydot);
  }
  bool counts_for_outcome() const override { return m_.counts_for_outcome(); }
  long rhs_evaluations() const override { return m_.rhs_evaluations(); }

 private:
  Dynamics& m_;
  std::vector<double> y0_;
  std::shared_ptr<const Eigen::MatrixXf> first_jacobian_;
  bool handed_over_ = false;
};

// A DriverResult of one state (the solve's last), with its one sample as the history.
DriverResult single_state(Dynamics& m, const std::vector<double>& y, Outcome outcome,
                          const std::string& note) {
  DriverResult d;
  d.outcome = outcome;
  d.state = y;
  d.note = note;
  d.rhs_evaluations = m.rhs_evaluations();
  if (const std::optional<SampleValues> v = m.sample(y.data())) {
    std::vector<double> ydot(y.size());
    History& h = d.history;
    h.t = {0.0}, h.area = {v->area}, h.volume = {v->volume}, h.length = {v->length};
    h.axial_length = {v->axial_length}, h.velocity = {v->velocity};
    h.pressure_drop = {v->pressure_drop};
    h.normal_velocity = {m.rhs(y.data(), ydot.data()) ? m.normal_velocity(y.data(), ydot.data())
                                                      : NAN};
  } else {
    d.outcome = Outcome::Diverged;
  }
  return d;
}

// The verification run's verdict: steady and back within twice the perturbation (verified),
// or gone from the solution (an unstable equilibrium), or not steady by the criterion.
void judge_verification(Dynamics& m, const std::vector<double>& solution, SteadySolveReport& report,
                        DriverResult& d) {
  // The displacement without the neutral motion (the slow rigid rotation about the axis of
  // the circular pore that the discrete wall leaves and time stepping follows).
  const int n = m.state_size();
  VectorXd moved_by = Eigen::Map<const VectorXd>(d.state.data(), n) -
                      Eigen::Map<const VectorXd>(solution.data(), n);
  for (const VectorXd& u : neutral_basis(m, Eigen::Map<const VectorXd>(solution.data(), n)))
    moved_by -= u.dot(moved_by) * u;
  const double moved = moved_by.cwiseAbs().maxCoeff();
  report.verification_displacement = moved;
  if (d.outcome == Outcome::Steady && moved <= 2.0 * report.perturbation) {
    report.stable = true;
  } else if (moved > 2.0 * report.perturbation) {
    d.outcome = Outcome::UnstableEquilibrium;
    char note[200];
    std::snprintf(note, sizeof note,
                  "steady solve: the verification run left the solution (it moved %.2e ell from "
                  "a perturbation of %.0e)",
                  moved, report.perturbation);
    d.note = note;
  } else {
    d.note = "steady solve: the verification run was not steady by the run's criterion";
  }
}

}  // namespace

DriverResult steady_drive(Dynamics& m, const Integration& how, const RunControl& control,
                          const std::string& scene_json, const std::vector<double>& y0,
                          const std::string& first_guess, SteadySolveReport& report,
                          const SteadySolveOptions& o) {
  const auto start = Clock::now();
  report = {};
  report.first_guess = first_guess;
  report.stability_threshold = kMarginalRate;
  report.verification_method =
      control.time_stepping
          ? "BDF run from the solution perturbed along the least stable mode; steady by the "
            "run's criterion and back within twice the perturbation"
          : "none: the model's time stepping does not fit in memory; stable by the rightmost "
            "eigenvalues of the exact Jacobian only (stability)";
  SteadySolveOptions keep = o;
  keep.keep_jacobian = control.time_stepping;  // for the verification run's first step
  report.solve = solve_steady(m, y0, keep);
  const SteadySolveResult& s = report.solve;
  auto timed = [&](DriverResult d) {
    d.wall_seconds = seconds_since(start);
    return d;
  };
  if (!s.converged)
    return timed(single_state(m, s.state, Outcome::Diverged, "steady solve: " + s.note));
  if (!(s.stability.rightmost <= report.stability_threshold)) {
    char note[240];
    std::snprintf(note, sizeof note,
                  "steady solve: an equilibrium that time stepping leaves (rightmost eigenvalue "
                  "%.3g V/ell; %s); run without --steady for the state the flow reaches",
                  s.stability.rightmost, s.stability.note.c_str());
    return timed(single_state(m, s.state, Outcome::UnstableEquilibrium, note));
  }
  report.marginal = s.stability.rightmost > 0.0;
  if (!control.time_stepping) {
    // No BDF run fits in memory: the steady, linearly stable state is the answer, unverified.
    report.verification = "not run";
    return timed(single_state(m, s.state, Outcome::Steady,
                              "steady solve: converged and linearly stable (rightmost eigenvalue " +
                                  std::to_string(s.stability.rightmost) +
                                  "); not verified by time stepping, which does not fit in "
                                  "memory at this mesh"));
  }
  // Verification: the time stepper from the solution, perturbed along the least stable mode.
  // Up to 1e-3 ell, above the BDF's own error over the run, but small enough that the mode's
  // own motion, |lambda| times the perturbation, stays at 0.3 of the criterion's tolerance
  // (the least stable mode can be the drift's, at rate 1: axisym a/R 0.7, Ca 0.01).
  const double rate = std::max(std::abs(s.stability.rightmost), 1e-12);
  report.perturbation = std::min(1e-3, 0.3 * control.criteria.steady_tol / rate);
  std::vector<double> yv = s.state;
  for (std::size_t i = 0; i < yv.size() && i < s.stability.least_stable_mode.size(); ++i)
    yv[i] += report.perturbation * s.stability.least_stable_mode[i];
  StartingAt from(m, yv, std::move(report.solve.model_jacobian));
  Integration hv = how;
  // The window plus three samples: the criterion may leave out the first ones, where the
  // perturbation's part off the mode (the mode is a Ritz vector) decays within the first step.
  hv.t_end = control.criteria.steady_window + 3.0 * control.sample_interval;
  hv.restart_steps = 0;  // no checkpoints: a verification run is redone, not resumed
  // Steps of one sample interval from the first: from a steady state the integrator's own
  // first step is small and grows step by step, each step a new LU of I - gamma J, the dear
  // part in 3D. Capped steps only add accuracy.
  hv.first_step = hv.max_step = control.sample_interval;
  RunControl vc = control;
  vc.confirm_steady = nullptr;  // the solution is the check's own answer
  DriverResult d = drive(from, hv, vc, scene_json);
  report.verification = std::string(outcome_name(d.outcome));
  report.verification_residual = d.steady_residual;
  report.verification_jacobians = d.jacobian_evaluations - (from.handed_over() ? 1 : 0);
  report.verification_factorizations = d.linear_setups;
  report.verification_seconds = d.wall_seconds;
  judge_verification(m, s.state, report, d);
  return timed(std::move(d));
}

std::function<SteadyCheck(const std::vector<double>&, double)> steady_check(Dynamics& m) {
  return [&m](const std::vector<double>& y, double t) {
    const auto start = Clock::now();
    SteadyCheck c;
    c.t = t;
    c.allowed_change = kSteadyChange;
    // From pseudo-time steps of the default size: the solve follows the flow where the state
    // is not yet near steady, and lands on the fixed point the flow goes to.
    const SteadySolveResult s = solve_steady(m, y);
    c.residual = s.residual;
    c.rightmost = s.stability.rightmost;
    if (s.converged) c.solution = s.state;
    const std::optional<SampleValues> a = m.sample(y.data());
    const std::optional<SampleValues> b = s.converged ? m.sample(s.state.data()) : std::nullopt;
    if (a && b) {
      c.change_length = b->length / a->length - 1.0;
      c.change_axial_length = b->axial_length / a->axial_length - 1.0;
      c.change_velocity = b->velocity / a->velocity - 1.0;
    }
    const double change = std::max(
        {std::abs(c.change_length), std::abs(c.change_axial_length), std::abs(c.change_velocity)});
    char note[240];
    if (!s.converged) {
      std::snprintf(note, sizeof note, "the steady solve from it did not converge: %s",
                    s.note.c_str());
    } else if (!(s.stability.rightmost <= kMarginalRate)) {
      std::snprintf(note, sizeof note,
                    "the steady solve from it reached an equilibrium time stepping leaves "
                    "(rightmost eigenvalue %.3g V/ell)",
                    s.stability.rightmost);
    } else if (!(change <= kSteadyChange)) {
      std::snprintf(note, sizeof note,
                    "the fixed point near it differs by %.2g in L, L_a or v (allowed %.0e)", change,
                    kSteadyChange);
    } else {
      c.confirmed = true;
      std::snprintf(note, sizeof note,
                    "the steady solve from it converged (residual %.1e) to a linearly stable "
                    "state (rightmost eigenvalue %.3g V/ell) that differs by %.1e at most",
                    s.residual, s.stability.rightmost, change);
    }
    c.note = note;
    c.wall_seconds = seconds_since(start);
    return c;
  };
}

namespace {

// The solve from the state a BDF run reaches by t_end (or its outcome, if earlier); `before`
// says what was tried first, if anything. The runs start at `start` (empty: the model's
// initial state).
DriverResult solve_from_time_stepping(Dynamics& m, const Integration& how,
                                      const RunControl& control, const Scene& s, double t_end,
                                      const std::string& before, SteadySolveReport& report,
                                      const SteadySolveOptions& o,
                                      const std::vector<double>& start = {}) {
  StartingAt at(m, start.empty() ? m.initial_state() : start);
  Integration pre = how;
  pre.t_end = std::min(t_end, how.t_end);
  pre.restart_steps = 0;
  RunControl quiet = control;
  quiet.folder.clear();
  quiet.confirm_steady = nullptr;  // the solve follows
  quiet.snapshot_interval = 0.0;
  // The solve polishes what the run reaches: ten times the criterion's tolerance is enough,
  // and a run can hover near the tolerance itself for a long time (3D reference case, level 2).
  quiet.criteria.steady_tol *= 10.0;
  const DriverResult d = drive(at, pre, quiet, scene_to_json(s));
  if (d.outcome == Outcome::Diverged)
    return single_state(m, d.state, Outcome::Diverged,
                        "steady solve: the first-guess run " + d.note);
  char name[160];
  std::snprintf(name, sizeof name, "the time-stepped state at t = %.3g (%s, %.1f s)", d.time,
                std::string(outcome_name(d.outcome)).c_str(), d.wall_seconds);
  DriverResult r =
      steady_drive(m, how, control, scene_to_json(s), d.state, before + name, report, o);
  // Where time stepping's verdicts are checked (axisymmetric pores), an equilibrium the flow
  // leaves is no answer either: the flow's outcome, checked, is (from the first-guess state the
  // solve can land on a spurious one, far shorter than the flow's).
  const bool unstable = r.outcome == Outcome::UnstableEquilibrium;
  if (report.solve.converged && !(unstable && control.confirm_steady)) return r;
  // No convergence from the state the flow reaches either: the answer is time stepping's, not
  // "diverged" (near Ca_max the solve can stall from a state time stepping has nearly settled,
  // and above it the flow elongates). A run that stopped early, at the loose tolerance or at
  // kFirstGuessTime, is run again to the outcome by the run's own criterion.
  const std::string failed =
      report.solve.converged ? "an equilibrium time stepping leaves" : "no convergence";
  const bool early =
      d.outcome == Outcome::Steady || (d.outcome == Outcome::TimeLimit && t_end < how.t_end);
  if (early && control.progress)
    control.progress("steady: " + failed + " from " + std::string(name) +
                     "; time stepping to the outcome by the run's criterion");
  DriverResult t = early ? drive(at, how, control, scene_to_json(s)) : d;
  // A verdict the check confirmed comes with the fixed point its solve converged to: that
  // state, checked for stability and verified, is the answer (where the solve from the
  // first-guess state stalled and the flow then left a plateau: docs/method.md 6.4). The solve
  // from it is already converged; it is not done again.
  if (early && t.outcome == Outcome::Steady && t.steady_check && t.steady_check->confirmed) {
    char confirmed[112];
    std::snprintf(confirmed, sizeof confirmed,
                  "the fixed point of the check at the time-stepped state at t = %.3g", t.time);
    SteadySolveReport again;
    DriverResult r2 =
        steady_drive(m, how, control, scene_to_json(s), t.steady_check->solution,
                     before + "after " + failed + " from " + name + ": " + confirmed, again, o);
    if (again.solve.converged && r2.outcome == Outcome::Steady) {
      report = std::move(again);
      return r2;
    }
  }
  t.note = "steady solve: " + (report.solve.converged ? failed : report.solve.note) + " from " +
           before + name + "; the outcome is time stepping's" +
           (t.note.empty() ? "" : "; " + t.note);
  return t;
}

// A state with the model's initial volume: y scaled about the origin (the capsule frame's
// centroid; both models' states are node positions). A shape interpolated from a coarser mesh
// is off in volume by the interpolation's error (1.25 % from level 2 to 3 at a/ell 0.7, Ca
// 0.005); time stepping conserves the volume it starts with, so its steady state would keep it.
std::vector<double> with_initial_volume(Dynamics& m, std::vector<double> y) {
  const std::optional<SampleValues> v = m.sample(y.data());
  const std::optional<SampleValues> v0 = m.sample(m.initial_state().data());
  if (!v || !v0 || !(v->volume > 0) || !(v0->volume > 0)) return y;
  const double s = std::cbrt(v0->volume / v->volume);
  for (double& x : y) x *= s;
  return y;
}

// After a solve from a coarser mesh's shape that wandered without a new lowest residual (G
// kinks at the scale of the steps: the 3D tension-field membrane in the square pore at level
// 3): time stepping from its lowest iterate to the run's own criterion. A second solve from
// the time-stepped state would only wander again (about 10 minutes at level 3).
DriverResult time_step_from_best(Dynamics& m, const Integration& how, const RunControl& control,
                                 const Scene& s, const SteadySolveReport& report) {
  if (control.progress)
    control.progress("steady: the solve wandered (" + report.solve.note +
                     "); time stepping from its lowest iterate to the run's criterion");
  StartingAt at(m, with_initial_volume(m, report.solve.state));
  DriverResult t = drive(at, how, control, scene_to_json(s));
  t.note = "steady solve: " + report.solve.note + " from " + control.first_guess_name +
           "; the outcome is time stepping's from its lowest iterate" +
           (t.note.empty() ? "" : "; " + t.note);
  return t;
}

}  // namespace

DriverResult drive_scene(Dynamics& m, const Integration& how, const RunControl& control,
                         const Scene& s, const Checkpoint* from,
                         std::optional<SteadySolveReport>& report) {
  if (!s.steady_solve) return drive(m, how, control, scene_to_json(s), from);
  SteadySolveOptions o;
  o.progress = control.progress;
  report.emplace();
  if (!control.time_stepping) {
    // Nothing to fall back on: the solve from the given guess is the run. That guess is a
    // coarser level's steady shape: Newton from the first step (every new shift s costs an
    // LU, the dearest step at 3D level 4).
    if (control.first_guess.empty())
      return single_state(m, m.initial_state(), Outcome::Diverged,
                          "steady solve: no first guess, and time stepping to one does not fit "
                          "in memory at this mesh");
    o.dtau0 = 100.0;
    return steady_drive(m, how, control, scene_to_json(s), control.first_guess,
                        control.first_guess_name, *report, o);
  }
  // No first guess: a short time-stepped run, which also puts the solve on the branch the flow
  // reaches (from the initial sphere at small Ca, where the membrane is stiff, pseudo-transient
  // continuation alone wanders: a/R = 0.9, Ca = 0.01 did not converge in its steps).
  if (control.first_guess.empty())
    return solve_from_time_stepping(m, how, control, s, kFirstGuessTime, "", *report, o);
  if (control.first_guess_is_flow_state &&
      control.criteria.steady_criterion == SteadyCriterion::Shape)
    o.settle_below = control.criteria.steady_tol;
  DriverResult d = steady_drive(m, how, control, scene_to_json(s), control.first_guess,
                                control.first_guess_name, *report, o);
  if (report->solve.converged && d.outcome != Outcome::UnstableEquilibrium) return d;
  o.settle_below = 0.0;
  // The given guess did not lead to a steady state (the 3D plain membrane buckles away from
  // the axisymmetric shape where it is compressed), or led to one time stepping leaves (the
  // 3D tension-field membrane near the axisymmetric shape): time stepping to the run's own
  // outcome, then the solve from there.
  char unstable[96];
  std::snprintf(unstable, sizeof unstable,
                "an equilibrium time stepping leaves, rightmost eigenvalue %.3g",
                report->solve.stability.rightmost);
  const std::string before =
      "after " +
      std::string(report->solve.converged ? unstable
                                          : "no convergence (" + report->solve.note + ")") +
      " from " + control.first_guess_name + ": ";
  // From a coarser mesh's steady shape the time stepping starts at the solve's best iterate
  // (nearer the steady state than the guess: a shape of this mesh, residual no higher; the
  // time in the history is then counted from it), from the axisymmetric shape at the initial
  // one (an unbuckled equilibrium is left only slowly: it is no state of the flow).
  const bool from_guess = control.first_guess_is_flow_state;
  const bool from_best = from_guess && !report->solve.converged && !report->solve.state.empty();
  if (from_best && report->solve.cycled) return time_step_from_best(m, how, control, s, *report);
  if (control.progress)
    control.progress("steady: " + before + "time stepping to the outcome" +
                     (from_best    ? " from the solve's best iterate"
                      : from_guess ? " from the first guess"
                                   : ""));
  const std::vector<double> start = from_best    ? with_initial_volume(m, report->solve.state)
                                    : from_guess ? with_initial_volume(m, control.first_guess)
                                                 : std::vector<double>{};
  return solve_from_time_stepping(m, how, control, s, how.t_end,
                                  before + (from_best    ? "time stepping from its best iterate: "
                                            : from_guess ? "time stepping from it: "
                                                         : ""),
                                  *report, o, start);
}

}  // namespace capsule::common
