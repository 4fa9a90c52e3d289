#include "common/run/driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/run/fault_seam.hpp"
#include "common/run/interrupt.hpp"
#include "common/run/live_files.hpp"
#include "common/solvers/time_integrator.hpp"

namespace capsule::common {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The stall watchdog. Model time must advance by kProgress (a thousandth of the sample
// interval, in ell / V) within kCreepSteps steps, or the steps carry the run nowhere (a node
// pressed onto the wall makes every larger step leave the fluid, and CVODE shrinks its steps
// to round-off and goes on for ever); and within a span of wall time that scales with the
// run's own cost (a level-4 step with its Jacobian and LU takes minutes): ten times the
// longest wall time the run has taken to advance by kProgress, at least kMinStallSeconds.
constexpr double kProgress = 1e-4;
constexpr long kCreepSteps = 100;
constexpr double kMinStallSeconds = 120.0;

class Watchdog {
 public:
  enum class Verdict { Going, Creeping, Idle };
  explicit Watchdog(double fixed_span) : fixed_(fixed_span) {}
  /// Integration::keep_going: false once the steps creep or the span has passed idle.
  bool keep_going(double t, long segment_steps) {
    if (segment_steps < segment_steps_) base_ += segment_steps_;  // a restart
    segment_steps_ = segment_steps;
    const long steps = base_ + segment_steps;
    const auto now = Clock::now();
    if (!std::isfinite(mark_) || std::abs(t - mark_) >= kProgress) {
      if (std::isfinite(mark_))
        longest_ = std::max(longest_, std::chrono::duration<double>(now - last_).count());
      mark_ = t, mark_steps_ = steps, last_ = now;
      return true;
    }
    if (steps - mark_steps_ >= kCreepSteps)
      verdict_ = Verdict::Creeping;
    else if (idle() > span())
      verdict_ = Verdict::Idle;
    return verdict_ == Verdict::Going;
  }
  /// The driver's own work between advances (samples, checkpoints) is not the integrator's.
  void resume() { last_ = Clock::now(); }
  double span() const { return fixed_ > 0 ? fixed_ : std::max(kMinStallSeconds, 10 * longest_); }
  double idle() const { return seconds_since(last_); }
  Verdict verdict() const { return verdict_; }

 private:
  const double fixed_;
  double mark_ = NAN;  // the model time at the last progress
  long mark_steps_ = 0, base_ = 0, segment_steps_ = 0;
  double longest_ = 0.0;
  Clock::time_point last_ = Clock::now();
  Verdict verdict_ = Verdict::Going;
};

Integration watched(const Integration& how, Watchdog& dog) {
  Integration w = how;
  if (w.stepper == Stepper::ExplicitFixed) return w;
  w.keep_going = [&dog](double t, long steps) {
    reach(FaultPoint::Evaluation);
    return interrupt_signal() == 0 && dog.keep_going(t, steps);
  };
  return w;
}

// One run of the driver: the loop of drive() and the steps it is made of.
class DriverRun {
 public:
  DriverRun(Dynamics& m, const Integration& how, const RunControl& control,
            const std::string& scene_json, const Checkpoint* from)
      : m_(m),
        dog_(control.stall_seconds),
        how_(watched(how, dog_)),
        control_(control),
        scene_json_(scene_json),
        n_(m.state_size()),
        wall_before_(from ? from->wall_seconds : 0.0),
        t_(from ? from->t : 0.0),
        t_start_(t_),
        // The restart schedule is part of the trajectory: a resumed run keeps the checkpoint's.
        restart_steps_(from ? from->restart_steps : how.restart_steps),
        steps_before_(from ? from->steps : 0),
        rhs_before_(from ? from->rhs : 0),
        integ_(m, how_, t_, start_state(m, from), from ? from->h : 0.0,
               from ? from->jacobian_state : std::vector<double>{}),
        detector_(control.criteria),
        snapshot_every_(
            control.snapshot_interval > 0
                ? std::max(1L, std::lround(control.snapshot_interval / control.sample_interval))
                : 0) {
    if (from) replay(*from);
    files_.emplace(control.folder, res_.history);
  }

  DriverResult run(bool fresh) {
    if (fresh) {
      outcome_ = sample();
      if (snapshot_every_) snapshot();
      samples_ = 1;
    }
    status("running");
    const InterruptPolling polling;  // a signal stops the steps, not the process
    while (!outcome_ && !res_.interrupted_by && t_ < how_.t_end - 1e-12) {
      dog_.resume();
      const int flag = integ_.advance(std::min(how_.t_end, t_ + control_.sample_interval), t_);
      if (flag < 0) {
        failed(flag);
        break;
      }
      if (interrupt_signal() != 0) {  // the explicit steppers are not polled within a sample
        res_.interrupted_by = interrupt_signal();
        break;
      }
      outcome_ = sample();
      if (outcome_ == Outcome::Steady && control_.confirm_steady) check_verdict();
      ++samples_;
      if (!outcome_ && snapshot_every_ && (samples_ - 1) % snapshot_every_ == 0) snapshot();
      if (!outcome_ && restart_steps_ > 0 && integ_.steps() >= restart_steps_) restart();
      report();
    }
    res_.outcome = outcome_.value_or(Outcome::TimeLimit);
    res_.steady_residual = detector_.steady_residual();
    res_.time = t_;
    res_.steps = total_steps();
    res_.rhs_evaluations = total_rhs();
    res_.jacobian_evaluations = integ_.jacobian_evaluations();
    res_.linear_setups = setups_before_ + integ_.linear_setups();
    res_.state.assign(integ_.y(), integ_.y() + n_);
    res_.wall_seconds = wall_before_ + seconds_since(start_);
    status(res_.interrupted_by ? "interrupted" : std::string(outcome_name(res_.outcome)));
    return std::move(res_);
  }

 private:
  static std::vector<double> start_state(const Dynamics& m, const Checkpoint* from) {
    std::vector<double> y0 = from ? from->y : m.initial_state();
    if (static_cast<int>(y0.size()) != m.state_size())
      throw std::runtime_error("the checkpoint's state does not match the model's mesh");
    return y0;
  }

  // A resumed run: the detector sees again the samples it saw before the checkpoint.
  void replay(const Checkpoint& from) {
    res_.history = from.history;
    counted_ = from.counted;
    for (std::size_t i = 0; i < res_.history.t.size(); ++i)
      if (counted_[i])
        detector_.add({res_.history.t[i], res_.history.area[i], res_.history.volume[i],
                       res_.history.length[i], true, res_.history.normal_velocity[i]});
    samples_ = static_cast<long>(res_.history.t.size());
    res_.snapshots = from.snapshots;
    res_.checkpoints = from.written;
  }

  // Why the integrator gave up: a stall (the watchdog, or steps at the floor) or divergence.
  void failed(int flag) {
    const IntegratorStats st = integ_.stats();
    char line[400];
    std::snprintf(line, sizeof line,
                  "at t = %.6g: last step %.3g, next %.3g, order %d; in this segment %ld steps, "
                  "%ld error-test and %ld Newton convergence failures",
                  st.t_reached, st.last_step, st.next_step, st.order, st.steps,
                  st.error_test_failures, st.convergence_failures);
    std::string why;
    if (integ_.stopped() && interrupt_signal() != 0) {
      res_.interrupted_by = interrupt_signal();
      return;
    }
    if (integ_.stopped() && dog_.verdict() == Watchdog::Verdict::Creeping) {
      outcome_ = Outcome::Stalled;
      char head[160];
      std::snprintf(head, sizeof head,
                    "%ld steps advanced model time by less than %g (the steps fell to round-off) ",
                    kCreepSteps, kProgress);
      why = head;
    } else if (integ_.stopped()) {
      outcome_ = Outcome::Stalled;
      char head[160];
      std::snprintf(head, sizeof head,
                    "model time advanced by less than %g over %.0f s of wall time (the stall "
                    "watchdog's span) ",
                    kProgress, dog_.idle());
      why = head;
    } else {
      outcome_ = Outcome::Diverged;
      why = "integrator failed (flag " + std::to_string(flag) + "): " + integ_.message() + "; ";
    }
    res_.note = why + line;
    const std::string limits = m_.describe_limits(integ_.y());
    if (!limits.empty()) res_.note += "; " + limits;
  }

  std::optional<Outcome> sample() {
    std::optional<SampleValues> v = m_.sample(integ_.y());
    // Only finite samples enter the history, so no output ever holds a NaN.
    if (!v || !std::isfinite(v->area) || !std::isfinite(v->volume) || !std::isfinite(v->length))
      return Outcome::Diverged;
    // The motion of the state: the solution's derivative, or at the start the right-hand side.
    ydot_.resize(n_);
    if (integ_.derivative(t_, ydot_.data()) || m_.rhs(integ_.y(), ydot_.data()))
      v->normal_velocity = m_.normal_velocity(integ_.y(), ydot_.data());
    else
      v->normal_velocity = NAN;
    History& h = res_.history;
    h.t.push_back(t_), h.area.push_back(v->area), h.volume.push_back(v->volume);
    h.length.push_back(v->length), h.axial_length.push_back(v->axial_length);
    h.velocity.push_back(v->velocity), h.pressure_drop.push_back(v->pressure_drop);
    h.normal_velocity.push_back(v->normal_velocity);
    files_->append(h);
    counted_.push_back(m_.counts_for_outcome());
    if (!counted_.back()) return std::nullopt;
    detector_.add({t_, v->area, v->volume, v->length, true, v->normal_velocity});
    return detector_.check();
  }

  // The criterion's steady verdict at t_, checked (RunControl::confirm_steady): a rejected
  // one lets the run go on, and the criterion is heard again 1, 2, 4, ... windows later.
  void check_verdict() {
    const std::vector<double> y(integ_.y(), integ_.y() + n_);
    SteadyCheck c = control_.confirm_steady(y, t_);
    if (res_.steady_check) {
      c.attempts = res_.steady_check->attempts + 1;
      c.rejected_at = res_.steady_check->rejected_at;
      c.rejected_why = res_.steady_check->rejected_why;
    } else {
      c.attempts = 1;
    }
    // The check evaluated the model elsewhere; its last evaluation is the run's state again
    // (a model may keep what its last right-hand side computed, for the outputs).
    m_.rhs(y.data(), ydot_.data());
    if (!c.confirmed && c.attempts >= control_.max_steady_checks) {
      c.note = "not confirmed in " + std::to_string(c.attempts) +
               " checks, the criterion's verdict stands: the change still to come is not "
               "bounded (last check: " +
               c.note + ")";
    } else if (!c.confirmed) {
      c.rejected_at.push_back(t_);
      c.rejected_why.push_back(c.note);
      const double wait =
          std::ldexp(control_.criteria.steady_window, static_cast<int>(c.rejected_at.size()) - 1);
      detector_.defer_steady(t_ + wait - 0.5 * control_.sample_interval);  // samples drift
      outcome_.reset();
      if (control_.progress)
        control_.progress(how_.label + ": the steady verdict at t = " + std::to_string(t_) +
                          " is not confirmed (" + c.note + "); going on");
    }
    res_.steady_check = std::move(c);
  }

  void snapshot() { res_.snapshots.push_back({t_, {integ_.y(), integ_.y() + n_}}); }

  // A restart at a sample time: the interpolated state and the next step size are all the
  // integrator carries over, so a resumed run can do exactly the same.
  void restart() {
    const double h = integ_.next_step();
    steps_before_ += integ_.steps();
    setups_before_ += integ_.linear_setups();
    integ_.restart(t_, h);
    if (control_.folder.empty()) return;
    Checkpoint cp;
    cp.scene_json = scene_json_;
    cp.t = t_, cp.h = h, cp.steps = steps_before_, cp.rhs = total_rhs();
    cp.restart_steps = restart_steps_, cp.written = ++res_.checkpoints;
    cp.wall_seconds = wall_before_ + seconds_since(start_);
    cp.y.assign(integ_.y(), integ_.y() + n_);
    cp.history = res_.history;
    cp.counted = counted_;
    cp.snapshots = res_.snapshots;
    cp.jacobian_state = integ_.jacobian_state();
    write_checkpoint(control_.folder, cp);
    status("running");
    reach(FaultPoint::CheckpointWritten);
  }

  // status.json about every second, a progress line about every two seconds.
  void report() {
    const auto now = Clock::now();
    if (now - last_status_ > std::chrono::seconds(1)) last_status_ = now, status("running");
    if (!control_.progress || now - last_report_ <= std::chrono::seconds(2)) return;
    last_report_ = now;
    const History& h = res_.history;
    char line[240];
    int k = std::snprintf(line, sizeof line,
                          "%s: t = %.2f / %g, area change %+.2e, normal velocity %.1e, L = %.4f, "
                          "%ld steps, %ld rhs, %d checkpoints, %.0f s",
                          how_.label.c_str(), t_, how_.t_end,
                          h.area.empty() ? 0.0 : h.area.back() - 1.0,
                          h.normal_velocity.empty() ? 0.0 : h.normal_velocity.back(),
                          h.length.empty() ? 0.0 : h.length.back(), total_steps(), total_rhs(),
                          res_.checkpoints, wall_before_ + seconds_since(start_));
    // Where a Jacobian and an LU cost minutes (3D level 4), say how many there were.
    if (how_.stepper == Stepper::Bdf && how_.model_jacobian && k > 0)
      std::snprintf(line + k, sizeof line - k, " (%ld Jacobians, %ld LUs)",
                    integ_.jacobian_evaluations(), setups_before_ + integ_.linear_setups());
    control_.progress(line);
  }

  void status(const std::string& state) {
    const double wall = seconds_since(start_);
    files_->status(state, t_, how_.t_end, total_steps(), total_rhs(), wall_before_ + wall,
                   res_.checkpoints, t_ > t_start_ ? wall / (t_ - t_start_) : NAN);
  }

  // Steps and rhs evaluations of the segments before the last restart count too (the
  // integrator's own counters start again at every restart).
  long total_steps() const { return steps_before_ + integ_.steps(); }
  long total_rhs() const { return rhs_before_ + m_.rhs_evaluations(); }

  Dynamics& m_;
  Watchdog dog_;
  const Integration how_;
  const RunControl& control_;
  const std::string& scene_json_;
  const int n_;
  const Clock::time_point start_ = Clock::now();
  const double wall_before_;
  double t_;
  const double t_start_;
  const int restart_steps_;
  long steps_before_;
  long setups_before_ = 0;
  const long rhs_before_;
  TimeIntegrator integ_;
  OutcomeDetector detector_;
  const long snapshot_every_;
  std::optional<LiveFiles> files_;
  DriverResult res_;
  std::vector<char> counted_;
  std::vector<double> ydot_;
  std::optional<Outcome> outcome_;
  long samples_ = 0;
  Clock::time_point last_status_ = start_, last_report_ = start_;
};

}  // namespace

DriverResult drive(Dynamics& m, const Integration& how, const RunControl& control,
                   const std::string& scene_json, const Checkpoint* from) {
  DriverRun run(m, how, control, scene_json, from);
  return run.run(from == nullptr);
}

Integration integration(const IntegrationDefaults& d, double t_end, double dt,
                        const RunControl& control) {
  Integration how;
  how.label = d.label;
  how.t_end = t_end;
  how.model_jacobian = control.model_jacobian;
  how.rtol = control.rtol > 0 ? control.rtol : d.rtol;
  how.atol = control.atol > 0 ? control.atol : d.atol;
  how.restart_steps = control.restart_steps > 0 ? control.restart_steps : d.restart_steps;
  how.linear_solver = d.linear_solver;
  if (dt > 0.0) {
    how.stepper = Stepper::ExplicitFixed, how.dt = dt, how.max_steps = d.max_fixed_steps;
  } else if (control.implicit) {
    how.stepper = Stepper::Bdf, how.max_steps = d.max_bdf_steps;
  } else {
    how.stepper = Stepper::ExplicitAdaptive, how.max_steps = d.max_fixed_steps;
  }
  return how;
}

void fill_from_driver(RunResult& r, DriverResult&& d) {
  r.outcome = d.outcome;
  r.steady_residual = d.steady_residual;
  r.steady_check = std::move(d.steady_check);
  r.interrupted_by = d.interrupted_by;
  r.time = d.time;
  r.steps = d.steps;
  r.rhs_evaluations = d.rhs_evaluations;
  r.history = std::move(d.history);
  r.state = std::move(d.state);
  if (!d.note.empty()) r.note = d.note;
  if (r.outcome == Outcome::Diverged) {
    r.velocity = r.pressure_drop = r.area = r.volume = NAN;
    r.metrics.length = r.metrics.axial_length = NAN;
    r.metrics.tau1_max = r.metrics.tau2_min = r.metrics.apparent_size_ratio = NAN;
  }
}

double usable_memory_bytes() {
  return 0.8 * static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
         static_cast<double>(::sysconf(_SC_PAGESIZE));
}

}  // namespace capsule::common
