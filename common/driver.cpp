#include "common/driver.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/io.hpp"

namespace capsule::common {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// --- SUNDIALS callbacks: the model says false, the integrator hears "recoverable" (1).

int rhs_callback(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  return static_cast<Dynamics*>(data)->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;
}

int jacobian_callback(sunrealtype, N_Vector y, N_Vector, SUNMatrix jac, void* data, N_Vector,
                      N_Vector, N_Vector) {
  return static_cast<Dynamics*>(data)->jacobian(N_VGetArrayPointer(y), SUNDenseMatrix_Data(jac))
             ? 0
             : 1;
}

// Integrator failures are outcomes (diverged), reported in summary.json, not on stderr.
void keep_message(int, const char*, const char*, char* msg, void* data) {
  *static_cast<std::string*>(data) = msg;
}

// A direct SUNLinearSolver on Eigen's blocked, multithreaded partial-pivoting LU: SUNDIALS'
// own dense LU is unblocked, and at 3 x 642 unknowns (3D level 2) it dominated the run.
struct EigenLu {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
};
SUNLinearSolver eigen_lu_solver(SUNContext ctx) {
  SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
  ls->content = new EigenLu;
  ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ls->ops->setup = [](SUNLinearSolver s, SUNMatrix a) -> int {
    const auto n = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(a));
    static_cast<EigenLu*>(s->content)
        ->lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(a), n, n));
    return 0;
  };
  ls->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) -> int {
    const auto n = static_cast<Eigen::Index>(N_VGetLength(b));
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n) =
        static_cast<EigenLu*>(s->content)
            ->lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), n));
    return 0;
  };
  ls->ops->free = [](SUNLinearSolver s) -> int {
    delete static_cast<EigenLu*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return 0;
  };
  return ls;
}

// The SUNDIALS objects of one run, freed in reverse order of creation (RAII).
class Integrator {
 public:
  Integrator(Dynamics& m, const Integration& how, double t0, const std::vector<double>& y0,
             double first_step)
      : how_(how) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create");
    const int n = m.state_size();
    y_ = N_VNew_Serial(n, ctx_);
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_));
    if (how.stepper == Stepper::Bdf) {
      cvode_ = CVodeCreate(CV_BDF, ctx_);
      CVodeInit(cvode_, rhs_callback, t0, y_);
      CVodeSStolerances(cvode_, how.rtol, how.atol);
      CVodeSetUserData(cvode_, &m);
      CVodeSetMaxNumSteps(cvode_, how.max_steps);
      CVodeSetErrHandlerFn(cvode_, keep_message, &message_);
      jac_ = SUNDenseMatrix(n, n, ctx_);
      ls_ = how.linear_solver == LinearSolver::EigenLu ? eigen_lu_solver(ctx_)
                                                       : SUNLinSol_Dense(y_, jac_, ctx_);
      CVodeSetLinearSolver(cvode_, ls_, jac_);
      if (how.model_jacobian) CVodeSetJacFn(cvode_, jacobian_callback);
      if (first_step > 0) CVodeSetInitStep(cvode_, first_step);
    } else {
      erk_ = ERKStepCreate(rhs_callback, t0, y_, ctx_);
      ERKStepSetUserData(erk_, &m);
      ERKStepSetMaxNumSteps(erk_, how.max_steps);
      ERKStepSetErrHandlerFn(erk_, keep_message, &message_);
      if (how.stepper == Stepper::ExplicitFixed) {
        ERKStepSetFixedStep(erk_, how.dt);
      } else {
        ERKStepSStolerances(erk_, how.rtol, how.atol);
        if (first_step > 0) ERKStepSetInitStep(erk_, first_step);
      }
    }
  }
  ~Integrator() {
    if (cvode_) CVodeFree(&cvode_);
    if (erk_) ERKStepFree(&erk_);
    if (ls_) SUNLinSolFree(ls_);
    if (jac_) SUNMatDestroy(jac_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Advances to tout; t is set to the time reached. Returns the SUNDIALS flag.
  int advance(double tout, double& t) {
    return cvode_ ? CVode(cvode_, tout, y_, &t, CV_NORMAL)
                  : ERKStepEvolve(erk_, tout, y_, &t, ARK_NORMAL);
  }
  /// Steps since the last (re)start: the integrators count from zero after a ReInit.
  long steps() const {
    long s = 0;
    if (cvode_)
      CVodeGetNumSteps(cvode_, &s);
    else
      ERKStepGetNumSteps(erk_, &s);
    return s;
  }
  double next_step() const {
    double h = 0;
    if (cvode_)
      CVodeGetCurrentStep(cvode_, &h);
    else
      ERKStepGetCurrentStep(erk_, &h);
    return h;
  }
  /// Restarts at (t, current state) with first step h, as a resumed run starts.
  void restart(double t, double h) {
    if (cvode_) {
      CVodeReInit(cvode_, t, y_);
      CVodeSetInitStep(cvode_, h);
    } else {
      ERKStepReInit(erk_, rhs_callback, t, y_);
      if (how_.stepper != Stepper::ExplicitFixed) ERKStepSetInitStep(erk_, h);
    }
  }
  const double* y() const { return N_VGetArrayPointer(y_); }
  const std::string& message() const { return message_; }

 private:
  Integration how_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  SUNMatrix jac_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* cvode_ = nullptr;
  void* erk_ = nullptr;
  std::string message_;
};

// history.csv (appended one line per sample: a run killed at any moment leaves every sample
// before the kill) and status.json (replaced atomically) of the run folder.
class LiveFiles {
 public:
  LiveFiles(const fs::path& folder, const History& h) : folder_(folder) {
    if (folder_.empty()) return;
    fs::create_directories(folder_);
    // A resumed run starts from the checkpoint's history: later lines of a killed run go.
    std::vector<std::vector<double>> cols;
    for (const std::vector<double>* c : h.columns()) cols.push_back(*c);
    write_csv(folder_ / "history.csv", {History::names.begin(), History::names.end()}, cols);
    file_ = std::fopen((folder_ / "history.csv").c_str(), "a");
    if (!file_) throw std::runtime_error("cannot append to " + (folder_ / "history.csv").string());
  }
  ~LiveFiles() {
    if (file_) std::fclose(file_);
  }
  LiveFiles(const LiveFiles&) = delete;
  LiveFiles& operator=(const LiveFiles&) = delete;

  void append(const History& h) {
    if (!file_) return;
    std::string line;
    char cell[32];
    for (const std::vector<double>* c : h.columns()) {
      const double v = c->back();
      // An empty cell, never "nan", where a quantity does not exist (no pore: no dP).
      std::snprintf(cell, sizeof cell, std::isfinite(v) ? "%.10g" : "", v);
      line += (line.empty() ? "" : ",") + std::string(cell);
    }
    line += '\n';
    std::fputs(line.c_str(), file_);
    std::fflush(file_);
  }

  void status(const std::string& state, double t, double t_end, long steps, long rhs, double wall,
              int checkpoints, double rate) {
    if (folder_.empty()) return;
    nlohmann::json j = {{"state", state},
                        {"time", t},
                        {"t_end", t_end},
                        {"steps", steps},
                        {"rhs_evaluations", rhs},
                        {"wall_seconds", wall},
                        {"checkpoints", checkpoints},
                        {"pid", static_cast<long>(::getpid())}};
    // Seconds per unit of simulated time so far, times what is left to t_end: an upper
    // bound, since most runs end at an outcome before t_end.
    j["estimated_seconds_left"] =
        rate > 0 && std::isfinite(rate) ? nlohmann::json((t_end - t) * rate) : nlohmann::json();
    write_text_atomic(folder_ / "status.json", j.dump(2) + "\n");
  }

 private:
  fs::path folder_;
  std::FILE* file_ = nullptr;
};

}  // namespace

DriverResult drive(Dynamics& m, const Integration& how, const RunControl& control,
                   const std::string& scene_json, const Checkpoint* from) {
  const auto start = Clock::now();
  const double wall_before = from ? from->wall_seconds : 0.0;
  const int n = m.state_size();
  DriverResult res;
  double t = from ? from->t : 0.0;
  const double t_start = t;
  const std::vector<double> y0 = from ? from->y : m.initial_state();
  if (static_cast<int>(y0.size()) != n)
    throw std::runtime_error("the checkpoint's state does not match the model's mesh");
  Integrator integ(m, how, t, y0, from ? from->h : 0.0);
  // The restart schedule is part of the trajectory: a resumed run keeps the checkpoint's.
  const int restart_steps = from ? from->restart_steps : how.restart_steps;

  // Steps and rhs evaluations of the segments before the last restart (the integrator's
  // own counters start again at every restart).
  long steps_before = from ? from->steps : 0;
  const long rhs_before = from ? from->rhs : 0;
  OutcomeDetector detector(control.criteria);
  std::vector<char> counted;
  std::optional<Outcome> outcome;

  auto sample = [&]() -> std::optional<Outcome> {
    const std::optional<SampleValues> v = m.sample(integ.y());
    // Only finite samples enter the history, so no output ever holds a NaN.
    if (!v || !std::isfinite(v->area) || !std::isfinite(v->volume) || !std::isfinite(v->length))
      return Outcome::Diverged;
    History& h = res.history;
    h.t.push_back(t), h.area.push_back(v->area), h.volume.push_back(v->volume);
    h.length.push_back(v->length), h.axial_length.push_back(v->axial_length);
    h.velocity.push_back(v->velocity), h.pressure_drop.push_back(v->pressure_drop);
    counted.push_back(m.counts_for_outcome());
    if (!counted.back()) return std::nullopt;
    detector.add({t, v->area, v->volume, v->length, true});
    return detector.check();
  };
  const long snapshot_every =
      control.snapshot_interval > 0
          ? std::max(1L, std::lround(control.snapshot_interval / control.sample_interval))
          : 0;
  auto snapshot = [&]() { res.snapshots.push_back({t, {integ.y(), integ.y() + n}}); };

  long samples = 0;
  if (from) {
    // Replay the recorded samples through the detector: it sees what it saw before.
    res.history = from->history;
    counted = from->counted;
    for (std::size_t i = 0; i < res.history.t.size(); ++i)
      if (counted[i])
        detector.add({res.history.t[i], res.history.area[i], res.history.volume[i],
                      res.history.length[i], true});
    samples = static_cast<long>(res.history.t.size());
    res.snapshots = from->snapshots;
    res.checkpoints = from->written;
  }
  LiveFiles files(control.folder, res.history);
  auto total_steps = [&] { return steps_before + integ.steps(); };
  auto total_rhs = [&] { return rhs_before + m.rhs_evaluations(); };
  auto status = [&](const std::string& state) {
    const double wall = seconds_since(start);
    files.status(state, t, how.t_end, total_steps(), total_rhs(), wall_before + wall,
                 res.checkpoints, t > t_start ? wall / (t - t_start) : NAN);
  };
  if (!from) {
    outcome = sample();
    if (!res.history.t.empty()) files.append(res.history);
    if (snapshot_every) snapshot();
    samples = 1;
  }
  status("running");

  auto last_report = start, last_status = start;
  while (!outcome && t < how.t_end - 1e-12) {
    const double tout = std::min(how.t_end, t + control.sample_interval);
    const int flag = integ.advance(tout, t);
    if (flag < 0) {
      outcome = Outcome::Diverged;
      res.note = "integrator failed (flag " + std::to_string(flag) + "): " + integ.message();
      break;
    }
    const std::size_t before = res.history.t.size();
    outcome = sample();
    if (res.history.t.size() > before) files.append(res.history);
    ++samples;
    if (!outcome && snapshot_every && (samples - 1) % snapshot_every == 0) snapshot();
    if (!outcome && restart_steps > 0 && integ.steps() >= restart_steps) {
      // A restart at a sample time: the interpolated state and the next step size are all
      // the integrator carries over, so a resumed run can do exactly the same.
      const double h = integ.next_step();
      steps_before += integ.steps();
      integ.restart(t, h);
      if (!control.folder.empty()) {
        Checkpoint cp;
        cp.scene_json = scene_json;
        cp.t = t, cp.h = h, cp.steps = steps_before, cp.rhs = total_rhs();
        cp.restart_steps = restart_steps, cp.written = ++res.checkpoints;
        cp.wall_seconds = wall_before + seconds_since(start);
        cp.y.assign(integ.y(), integ.y() + n);
        cp.history = res.history;
        cp.counted = counted;
        cp.snapshots = res.snapshots;
        write_checkpoint(control.folder, cp);
        status("running");
        if (control.kill_after_checkpoints > 0 && res.checkpoints >= control.kill_after_checkpoints)
          std::raise(SIGKILL);
      }
    }
    const auto now = Clock::now();
    if (now - last_status > std::chrono::seconds(1)) last_status = now, status("running");
    if (control.progress && now - last_report > std::chrono::seconds(2)) {
      last_report = now;
      const History& hh = res.history;
      char line[200];
      std::snprintf(line, sizeof line,
                    "%s: t = %.2f / %g, area change %+.2e, L = %.4f, %ld steps, %ld rhs, %d "
                    "checkpoints, %.0f s",
                    how.label.c_str(), t, how.t_end, hh.area.empty() ? 0.0 : hh.area.back() - 1.0,
                    hh.length.empty() ? 0.0 : hh.length.back(), total_steps(), total_rhs(),
                    res.checkpoints, wall_before + seconds_since(start));
      control.progress(line);
    }
  }
  res.outcome = outcome.value_or(Outcome::TimeLimit);
  res.time = t;
  res.steps = total_steps();
  res.rhs_evaluations = total_rhs();
  res.state.assign(integ.y(), integ.y() + n);
  res.wall_seconds = wall_before + seconds_since(start);
  status(std::string(outcome_name(res.outcome)));
  return res;
}

void fill_from_driver(RunResult& r, DriverResult&& d) {
  r.outcome = d.outcome;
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

}  // namespace capsule::common
