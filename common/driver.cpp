#include "common/driver.hpp"

#include "common/dense_lu.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spfgmr.h>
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

// What the SUNDIALS callbacks see: the model, and the last model Jacobian with the state it
// was evaluated at. A restart (ReInit) makes CVODE ask for a fresh Jacobian at its first
// step; the one in use is handed back instead (at 3D level 3 a Jacobian costs 11 s, and
// the restarts for checkpoints came every 10 steps).
struct CallbackData {
  Dynamics* model;
  std::vector<double> jac, jac_state;
  bool reuse_next = false;
  // After a restart, CVODE asks for a fresh Jacobian at every retry of its first step (it
  // takes none as current while no step is taken); on the Krylov route the one in use is
  // handed back for up to this many retries (a first step of order 1 at the step size of the
  // higher-order steps before the restart often fails its error test, not its Newton
  // iteration), and the renewal by counts decides its age. Not on the dense route: at level
  // 2 (a restart every 10 steps, to t = 2) it took 176 steps and 297 rhs against 151 and 231.
  int retries_left = 0;
  void* cvode = nullptr;
  long evaluations = 0;  // model Jacobians evaluated (not handed back)
  // LinearSolver::KrylovFloatLu: the model Jacobian at jac_state in single precision, and the
  // LU of I - lu_gamma jf that preconditions GMRES.
  std::vector<float> jf;
  FloatLu lu;
  double lu_gamma = 0.0;
  long factorizations = 0;
  // The renewal by counts (precond_stale): CVODE's Newton and GMRES iteration counts, summed
  // over restarts (a ReInit zeroes them), at the last J; the GMRES iterations per Newton
  // iteration just after it (negative while measured); a renewal's cost in GMRES iterations
  // (0: no renewal by counts).
  long newton_before = 0, gmres_before = 0;
  long newton_mark = 0, gmres_mark = 0;
  double fresh_rate = -1.0;
  double renewal_cost = 0.0;
};

// CVODE's Newton and GMRES iteration counts since the run (not the restart) began.
void iteration_counts(const CallbackData& d, long& newton, long& gmres) {
  CVodeGetNumNonlinSolvIters(d.cvode, &newton);
  CVodeGetNumLinIters(d.cvode, &gmres);
  newton += d.newton_before, gmres += d.gmres_before;
}

// Newton iterations over which a fresh preconditioner's GMRES rate is measured.
constexpr long kFreshRateNewtonIterations = 4;

// Whether the preconditioner has gone stale by the iterations it costs: once the GMRES
// iterations beyond its rate just after its J was taken have cost as much as a renewal (so
// the renewals never cost more than twice what the best times would: the ski-rental rule).
// Counted, not timed: a run does not depend on the machine's load.
bool precond_stale(CallbackData& d) {
  if (d.renewal_cost <= 0.0) return false;
  long newton = 0, gmres = 0;
  iteration_counts(d, newton, gmres);
  if (d.fresh_rate < 0.0) {  // the fresh rate first
    if (newton - d.newton_mark < kFreshRateNewtonIterations) return false;
    d.fresh_rate = double(gmres - d.gmres_mark) / double(newton - d.newton_mark);
    d.newton_mark = newton, d.gmres_mark = gmres;
    return false;
  }
  const double excess = double(gmres - d.gmres_mark) - d.fresh_rate * (newton - d.newton_mark);
  return excess > d.renewal_cost;
}

// Retries of the first step after a restart that still use the Jacobian handed back.
constexpr int kHandBackRetries = 3;

// --- SUNDIALS callbacks: the model says false, the integrator hears "recoverable" (1).

int rhs_callback(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  return static_cast<CallbackData*>(data)->model->rhs(N_VGetArrayPointer(y),
                                                      N_VGetArrayPointer(ydot))
             ? 0
             : 1;
}

// Whether the Jacobian in use is handed back instead of a fresh one: at the first call after
// a restart, and at the retries of the first step after it (CallbackData::retries_left). At
// level 4, a fresh one after each restart cost a J and an LU (600-1400 s on a loaded machine,
// against 15-45 s for a sample interval between restarts).
bool hand_back(CallbackData& d) {
  if (d.reuse_next) {
    d.reuse_next = false;
    return true;
  }
  long steps = 1;
  if (d.cvode) CVodeGetNumSteps(d.cvode, &steps);
  if (steps == 0 && d.retries_left > 0) {
    --d.retries_left;
    return true;
  }
  d.retries_left = 0;
  return false;
}

int jacobian_callback(sunrealtype, N_Vector y, N_Vector, SUNMatrix jac, void* data, N_Vector,
                      N_Vector, N_Vector) {
  auto* d = static_cast<CallbackData*>(data);
  double* out = SUNDenseMatrix_Data(jac);
  const bool reuse = hand_back(*d) && !d->jac.empty();
  if (reuse) {
    std::copy(d->jac.begin(), d->jac.end(), out);
    return 0;
  }
  const double* x = N_VGetArrayPointer(y);
  ++d->evaluations;
  if (!d->model->jacobian(x, out)) return 1;
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  d->jac.assign(out, out + n * n);
  d->jac_state.assign(x, x + n);
  return 0;
}

// The preconditioner set-up of the Krylov route. A fresh Jacobian when CVODE asks for one
// (jok false), except after a restart (hand_back, as on the dense route) and at the state of
// the one it has, or when the one in use has gone stale by its GMRES counts (precond_stale). The LU
// of I - gamma J is kept while |gamma / gamma_LU - 1| <= kGammaSlack, and CVODE asks for a set-up
// only beyond that (its default is 0.3): GMRES absorbs the difference. Chosen by the cost of the 3D
// reference case's start in level-4 units (a J 200 right-hand sides, an LU 120: level 4's 187 s,
// 112 s and about 0.93 s), slack 0.3 / 3 / 5: level 2 to t = 1 3510 / 1972 / 1612, level 3 to t =
// 0.3 2669 / 1958 / 1741 (slack 9 at level 2: 2295, GMRES failing more often).
constexpr double kGammaSlack = 5.0;
int precond_setup(sunrealtype, N_Vector y, N_Vector, booleantype jok, booleantype* jcur,
                  sunrealtype gamma, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  const auto n = static_cast<Eigen::Index>(N_VGetLength(y));
  const double* x = N_VGetArrayPointer(y);
  // CVODE asks again at every retry of its first step (jok false while no step is taken),
  // at the state of the J it has: 187 s each at level 4.
  const bool current =
      !d->jf.empty() && std::equal(x, x + n, d->jac_state.begin(), d->jac_state.end());
  const bool handed_back = hand_back(*d);
  const bool reuse =
      (jok || handed_back || current) && !d->jf.empty() && (current || !precond_stale(*d));
  *jcur = !reuse || current;
  if (!reuse) {
    d->jf.resize(static_cast<std::size_t>(n * n));
    ++d->evaluations;
    if (!d->model->jacobian_float(x, d->jf.data())) {
      d->jf.clear(), d->lu = FloatLu();  // nothing half-built is used again
      return 1;
    }
    d->jac_state.assign(x, x + n);
    iteration_counts(*d, d->newton_mark, d->gmres_mark), d->fresh_rate = -1.0;
  } else if (d->lu.rows() == n && std::abs(gamma / d->lu_gamma - 1.0) <= kGammaSlack) {
    return 0;
  }
  d->lu.compute_shifted(Eigen::Map<const Eigen::MatrixXf>(d->jf.data(), n, n), gamma, 1.0);
  d->lu_gamma = gamma;
  ++d->factorizations;
  return 0;
}

int precond_solve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype, sunrealtype,
                  int, void* data) {
  const auto* d = static_cast<CallbackData*>(data);
  const auto n = static_cast<Eigen::Index>(N_VGetLength(r));
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(z), n) =
      d->lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(r), n));
  return 0;
}

// Krylov dimension of the Krylov route's GMRES (CVODE's default is 5, too few where the
// preconditioner leaves out the wall and is stale; the 3D starts at levels 1-3 take 3.5-7
// right-hand sides per step, Newton iterations included).
constexpr int kKrylovDimension = 30;

// Integrator failures are outcomes (diverged), reported in summary.json, not on stderr.
void keep_message(int, const char*, const char*, char* msg, void* data) {
  *static_cast<std::string*>(data) = msg;
}

// A direct SUNLinearSolver on a blocked, multithreaded partial-pivoting LU: SUNDIALS' own
// dense LU is unblocked, and at 3 x 642 unknowns (3D level 2) it dominated the run. In single
// precision (FloatLu): the matrix is I - gamma J of the modified Newton iteration, whose J (the
// 3D model's leaves out the wall) is far less exact than float, and the error test does not
// depend on it; half the time and memory of double (level 3: 2.4 s against 4.5 s).
struct BlockedLuContent {
  FloatLu lu;
};
SUNLinearSolver blocked_lu_solver(SUNContext ctx) {
  SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
  ls->content = new BlockedLuContent;
  ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ls->ops->setup = [](SUNLinearSolver s, SUNMatrix a) -> int {
    const auto n = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(a));
    static_cast<BlockedLuContent*>(s->content)
        ->lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(a), n, n).cast<float>());
    return 0;
  };
  ls->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) -> int {
    const auto n = static_cast<Eigen::Index>(N_VGetLength(b));
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n) =
        static_cast<BlockedLuContent*>(s->content)
            ->lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), n));
    return 0;
  };
  ls->ops->free = [](SUNLinearSolver s) -> int {
    delete static_cast<BlockedLuContent*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return 0;
  };
  return ls;
}

// The SUNDIALS objects of one run, freed in reverse order of creation (RAII).
class Integrator {
 public:
  /// jacobian_state (a resumed run): the state of the Jacobian the checkpointed run was
  /// using, evaluated again here and used at the first step.
  Integrator(Dynamics& m, const Integration& how, double t0, const std::vector<double>& y0,
             double first_step, const std::vector<double>& jacobian_state)
      : how_(how) {
    cb_.model = &m;
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create");
    y_ = N_VNew_Serial(m.state_size(), ctx_);
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_));
    const double h0 = first_step > 0 ? first_step : how.first_step;
    if (how.stepper == Stepper::Bdf) {
      create_bdf(t0, h0);
      if (how.model_jacobian && !jacobian_state.empty()) evaluate_jacobian_at(jacobian_state);
    } else {
      erk_ = ERKStepCreate(rhs_callback, t0, y_, ctx_);
      ERKStepSetUserData(erk_, &cb_);
      ERKStepSetMaxNumSteps(erk_, how.max_steps);
      ERKStepSetErrHandlerFn(erk_, keep_message, &message_);
      if (how.stepper == Stepper::ExplicitFixed) {
        ERKStepSetFixedStep(erk_, how.dt);
      } else {
        ERKStepSStolerances(erk_, how.rtol, how.atol);
        if (h0 > 0) ERKStepSetInitStep(erk_, h0);
        if (how.max_step > 0) ERKStepSetMaxStep(erk_, how.max_step);
      }
    }
  }
  ~Integrator() {
    if (cvode_) CVodeFree(&cvode_);
    if (erk_) ERKStepFree(&erk_);
    if (ls_) SUNLinSolFree(ls_);
    if (jac_) SUNMatDestroy(jac_);
    if (dky_) N_VDestroy(dky_);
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
  /// Model Jacobians evaluated so far.
  long jacobian_evaluations() const { return cb_.evaluations; }
  /// Setups of the linear solver since the last (re)start (BDF; 0 otherwise).
  long linear_setups() const {
    if (how_.linear_solver == LinearSolver::KrylovFloatLu)
      return cb_.factorizations - factorizations_at_restart_;  // a set-up may keep the LU
    long s = 0;
    if (cvode_) CVodeGetNumLinSolvSetups(cvode_, &s);
    return s;
  }
  bool krylov() const { return how_.linear_solver == LinearSolver::KrylovFloatLu; }
  /// Restarts at (t, current state) with first step h, as a resumed run starts.
  void restart(double t, double h) {
    if (cvode_) {
      long newton = 0, gmres = 0;
      iteration_counts(cb_, newton, gmres);
      cb_.newton_before = newton, cb_.gmres_before = gmres;
      CVodeReInit(cvode_, t, y_);
      CVodeSetInitStep(cvode_, h);
      cb_.reuse_next = how_.model_jacobian;
      cb_.retries_left = krylov() ? kHandBackRetries : 0;
      factorizations_at_restart_ = cb_.factorizations;
    } else {
      ERKStepReInit(erk_, rhs_callback, t, y_);
      if (how_.stepper != Stepper::ExplicitFixed) ERKStepSetInitStep(erk_, h);
    }
  }
  const double* y() const { return N_VGetArrayPointer(y_); }
  /// dy/dt of the integrator's solution at t (within the last step); false before the first.
  bool derivative(double t, double* out) {
    if (steps() == 0) return false;
    if (!dky_) dky_ = N_VNew_Serial(N_VGetLength(y_), ctx_);
    const int flag = cvode_ ? CVodeGetDky(cvode_, t, 1, dky_) : ERKStepGetDky(erk_, t, 1, dky_);
    if (flag != 0) return false;
    std::copy_n(N_VGetArrayPointer(dky_), N_VGetLength(y_), out);
    return true;
  }
  const std::string& message() const { return message_; }
  /// The state of the model Jacobian in use (empty before the first one).
  const std::vector<double>& jacobian_state() const { return cb_.jac_state; }

 private:
  void create_bdf(double t0, double h0) {
    cvode_ = CVodeCreate(CV_BDF, ctx_);
    cb_.cvode = cvode_;
    CVodeInit(cvode_, rhs_callback, t0, y_);
    CVodeSStolerances(cvode_, how_.rtol, how_.atol);
    CVodeSetUserData(cvode_, &cb_);
    CVodeSetMaxNumSteps(cvode_, how_.max_steps);
    CVodeSetErrHandlerFn(cvode_, keep_message, &message_);
    if (how_.linear_solver == LinearSolver::KrylovFloatLu) {
      // Right-preconditioned flexible GMRES: the float LU is linear only to rounding
      // (see steady_solve.cpp); CVODE evaluates J v by difference quotients of the rhs.
      ls_ = SUNLinSol_SPFGMR(y_, SUN_PREC_RIGHT, kKrylovDimension, ctx_);
      CVodeSetLinearSolver(cvode_, ls_, nullptr);
      CVodeSetPreconditioner(cvode_, precond_setup, precond_solve);
      CVodeSetDeltaGammaMaxLSetup(cvode_, kGammaSlack);
      cb_.renewal_cost = how_.preconditioner_cost * static_cast<double>(N_VGetLength(y_));
    } else {
      const auto n = N_VGetLength(y_);
      jac_ = SUNDenseMatrix(n, n, ctx_);
      ls_ = how_.linear_solver == LinearSolver::BlockedLu ? blocked_lu_solver(ctx_)
                                                          : SUNLinSol_Dense(y_, jac_, ctx_);
      CVodeSetLinearSolver(cvode_, ls_, jac_);
      if (how_.model_jacobian) CVodeSetJacFn(cvode_, jacobian_callback);
    }
    if (h0 > 0) CVodeSetInitStep(cvode_, h0);
    if (how_.max_step > 0) CVodeSetMaxStep(cvode_, how_.max_step);
  }
  // A resumed run: the Jacobian the checkpointed run was using, for its first step.
  void evaluate_jacobian_at(const std::vector<double>& state) {
    const auto nn = static_cast<std::size_t>(state.size()) * state.size();
    ++cb_.evaluations;
    const bool ok =
        how_.linear_solver == LinearSolver::KrylovFloatLu
            ? (cb_.jf.resize(nn), cb_.model->jacobian_float(state.data(), cb_.jf.data()))
            : (cb_.jac.resize(nn), cb_.model->jacobian(state.data(), cb_.jac.data()));
    if (ok)
      cb_.jac_state = state, cb_.reuse_next = true,
      cb_.retries_left = krylov() ? kHandBackRetries : 0;
    else
      cb_.jac.clear(), cb_.jf.clear();
  }

  Integration how_;
  CallbackData cb_;
  long factorizations_at_restart_ = 0;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, dky_ = nullptr;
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

// One run of the driver: the loop of drive() and the steps it is made of.
class DriverRun {
 public:
  DriverRun(Dynamics& m, const Integration& how, const RunControl& control,
            const std::string& scene_json, const Checkpoint* from)
      : m_(m),
        how_(how),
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
        integ_(m, how, t_, start_state(m, from), from ? from->h : 0.0,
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
    while (!outcome_ && t_ < how_.t_end - 1e-12) {
      const int flag = integ_.advance(std::min(how_.t_end, t_ + control_.sample_interval), t_);
      if (flag < 0) {
        outcome_ = Outcome::Diverged;
        res_.note = "integrator failed (flag " + std::to_string(flag) + "): " + integ_.message();
        break;
      }
      outcome_ = sample();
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
    status(std::string(outcome_name(res_.outcome)));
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
    if (control_.kill_after_checkpoints > 0 && res_.checkpoints >= control_.kill_after_checkpoints)
      std::raise(SIGKILL);
  }

  // status.json about every second, a progress line about every 2 s.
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
  const Integration& how_;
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
  Integrator integ_;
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
