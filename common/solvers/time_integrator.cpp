#include "common/solvers/time_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spfgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common/solvers/dense_lu.hpp"
#include "common/solvers/sundials.hpp"

namespace capsule::common {

namespace {

// What the SUNDIALS callbacks see: the model, and the last model Jacobian with the state it
// was evaluated at. A restart (ReInit) makes CVODE ask for a fresh Jacobian at its first
// step; the one in use is handed back instead, since a Jacobian costs as much as hundreds of
// right-hand sides and restarts come at every checkpoint.
struct CallbackData {
  Dynamics* model;
  const Integration* how = nullptr;
  bool stopped = false;
  std::vector<double> jac, jac_state;
  bool reuse_next = false;
  // After a restart, CVODE asks for a fresh Jacobian at every retry of its first step (it
  // takes none as current while no step is taken); on the Krylov route the one in use is
  // handed back for up to this many retries (a first step of order 1 at the step size of the
  // higher-order steps before the restart often fails its error test, not its Newton
  // iteration), and the renewal by counts decides its age. Not on the dense route, where the
  // retries then took more steps (docs/method.md, decision records).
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

// Integration::keep_going at a callback: false (and stopped) once it says stop. The time and
// steps are CVODE's (the explicit steppers are not watched: they never shrink to a stall).
bool keep_going(CallbackData& d) {
  if (d.stopped) return false;
  if (!d.how->keep_going || !d.cvode) return true;
  double t = 0.0;
  long steps = 0;
  CVodeGetCurrentTime(d.cvode, &t);
  CVodeGetNumSteps(d.cvode, &steps);
  if (!d.how->keep_going(t, steps)) d.stopped = true;
  return !d.stopped;
}

// --- SUNDIALS callbacks: the model says false, the integrator hears "recoverable" (1); a
// stop (keep_going) is unrecoverable (-1).

int rhs_callback(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  if (!keep_going(*d)) return -1;
  return d->model->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;
}

// Whether the Jacobian in use is handed back instead of a fresh one: at the first call after
// a restart, and at the retries of the first step after it (CallbackData::retries_left).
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
  if (!keep_going(*d)) return -1;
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
// the one it has, or when the one in use has gone stale by its GMRES counts (precond_stale).
// The LU of I - gamma J is kept while |gamma / gamma_LU - 1| <= kGammaSlack, and CVODE asks for
// a set-up only beyond that (its default is 0.3): GMRES absorbs the difference, which is
// cheaper than an LU. The slack was chosen by the measured cost of the 3D reference case's
// start at levels 2 and 3 (docs/method.md, decision records).
constexpr double kGammaSlack = 5.0;
int precond_setup(sunrealtype, N_Vector y, N_Vector, booleantype jok, booleantype* jcur,
                  sunrealtype gamma, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  if (!keep_going(*d)) return -1;
  const auto n = static_cast<Eigen::Index>(N_VGetLength(y));
  const double* x = N_VGetArrayPointer(y);
  // CVODE asks again at every retry of its first step (jok false while no step is taken),
  // at the state of the J it has.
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

// Krylov dimension of the Krylov route's GMRES: CVODE's default of 5 is too few where the
// preconditioner leaves out the wall and is stale.
constexpr int kKrylovDimension = 30;

// Integrator failures are outcomes (diverged), reported in summary.json, not on stderr.
void keep_message(int, const char*, const char*, char* msg, void* data) {
  *static_cast<std::string*>(data) = msg;
}

// A direct SUNLinearSolver on a blocked, multithreaded partial-pivoting LU: SUNDIALS' own
// dense LU is unblocked and dominates a 3D run. In single precision (FloatLu): the matrix is
// I - gamma J of the modified Newton iteration, whose J (the 3D model's leaves out the wall) is
// far less exact than float, and the error test does not depend on it; half the time and
// memory of double.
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

void free_cvode(void* mem) {
  CVodeFree(&mem);
}
void free_erk(void* mem) {
  ERKStepFree(&mem);
}
using CvodeMemory = sundials::Owned<void*, free_cvode>;
using ErkMemory = sundials::Owned<void*, free_erk>;

}  // namespace

// The SUNDIALS objects, declared in order of creation so that they are freed in reverse.
struct TimeIntegrator::Impl {
  Integration how;
  CallbackData cb;
  long factorizations_at_restart = 0;
  sundials::Context ctx;
  sundials::Vector y, dky;
  sundials::Matrix jac;
  sundials::LinearSolver ls;
  CvodeMemory cvode;
  ErkMemory erk;
  std::string message;

  bool krylov() const { return how.linear_solver == LinearSolver::KrylovFloatLu; }

  void create_bdf(double t0, double h0) {
    cvode.reset(CVodeCreate(CV_BDF, ctx.get()));
    void* mem = cvode.get();
    cb.cvode = mem;
    CVodeInit(mem, rhs_callback, t0, y.get());
    CVodeSStolerances(mem, how.rtol, how.atol);
    CVodeSetUserData(mem, &cb);
    CVodeSetMaxNumSteps(mem, how.max_steps);
    CVodeSetErrHandlerFn(mem, keep_message, &message);
    if (krylov()) {
      // Right-preconditioned flexible GMRES: the float LU is linear only to rounding
      // (steady_solve.cpp); CVODE evaluates J v by difference quotients of the rhs.
      ls.reset(SUNLinSol_SPFGMR(y.get(), SUN_PREC_RIGHT, kKrylovDimension, ctx.get()));
      CVodeSetLinearSolver(mem, ls.get(), nullptr);
      CVodeSetPreconditioner(mem, precond_setup, precond_solve);
      CVodeSetDeltaGammaMaxLSetup(mem, kGammaSlack);
      cb.renewal_cost = how.preconditioner_cost * static_cast<double>(N_VGetLength(y.get()));
    } else {
      const auto n = N_VGetLength(y.get());
      jac.reset(SUNDenseMatrix(n, n, ctx.get()));
      ls.reset(how.linear_solver == LinearSolver::BlockedLu
                   ? blocked_lu_solver(ctx.get())
                   : SUNLinSol_Dense(y.get(), jac.get(), ctx.get()));
      CVodeSetLinearSolver(mem, ls.get(), jac.get());
      if (how.model_jacobian) CVodeSetJacFn(mem, jacobian_callback);
    }
    if (h0 > 0) CVodeSetInitStep(mem, h0);
    if (how.max_step > 0) CVodeSetMaxStep(mem, how.max_step);
  }

  void create_erk(double t0, double h0) {
    erk.reset(ERKStepCreate(rhs_callback, t0, y.get(), ctx.get()));
    void* mem = erk.get();
    ERKStepSetUserData(mem, &cb);
    ERKStepSetMaxNumSteps(mem, how.max_steps);
    ERKStepSetErrHandlerFn(mem, keep_message, &message);
    if (how.stepper == Stepper::ExplicitFixed) {
      ERKStepSetFixedStep(mem, how.dt);
    } else {
      ERKStepSStolerances(mem, how.rtol, how.atol);
      if (h0 > 0) ERKStepSetInitStep(mem, h0);
      if (how.max_step > 0) ERKStepSetMaxStep(mem, how.max_step);
    }
  }

  // A resumed run: the Jacobian the checkpointed run was using, for its first step.
  void evaluate_jacobian_at(const std::vector<double>& state) {
    const auto nn = static_cast<std::size_t>(state.size()) * state.size();
    ++cb.evaluations;
    const bool ok = krylov()
                        ? (cb.jf.resize(nn), cb.model->jacobian_float(state.data(), cb.jf.data()))
                        : (cb.jac.resize(nn), cb.model->jacobian(state.data(), cb.jac.data()));
    if (ok)
      cb.jac_state = state, cb.reuse_next = true, cb.retries_left = krylov() ? kHandBackRetries : 0;
    else
      cb.jac.clear(), cb.jf.clear();
  }
};

TimeIntegrator::TimeIntegrator(Dynamics& m, const Integration& how, double t0,
                               const std::vector<double>& y0, double first_step,
                               const std::vector<double>& jacobian_state)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.how = how;
  d.cb.model = &m;
  d.cb.how = &d.how;
  d.ctx = sundials::new_context();
  d.y = sundials::new_vector(m.state_size(), d.ctx);
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(d.y.get()));
  const double h0 = first_step > 0 ? first_step : how.first_step;
  if (how.stepper == Stepper::Bdf) {
    d.create_bdf(t0, h0);
    if (how.model_jacobian && !jacobian_state.empty()) d.evaluate_jacobian_at(jacobian_state);
  } else {
    d.create_erk(t0, h0);
  }
}

TimeIntegrator::~TimeIntegrator() = default;

int TimeIntegrator::advance(double tout, double& t) {
  Impl& d = *impl_;
  return d.cvode ? CVode(d.cvode.get(), tout, d.y.get(), &t, CV_NORMAL)
                 : ERKStepEvolve(d.erk.get(), tout, d.y.get(), &t, ARK_NORMAL);
}

long TimeIntegrator::steps() const {
  long s = 0;
  if (impl_->cvode)
    CVodeGetNumSteps(impl_->cvode.get(), &s);
  else
    ERKStepGetNumSteps(impl_->erk.get(), &s);
  return s;
}

double TimeIntegrator::next_step() const {
  double h = 0;
  if (impl_->cvode)
    CVodeGetCurrentStep(impl_->cvode.get(), &h);
  else
    ERKStepGetCurrentStep(impl_->erk.get(), &h);
  return h;
}

long TimeIntegrator::jacobian_evaluations() const {
  return impl_->cb.evaluations;
}

long TimeIntegrator::linear_setups() const {
  const Impl& d = *impl_;
  if (d.krylov()) return d.cb.factorizations - d.factorizations_at_restart;  // may keep the LU
  long s = 0;
  if (d.cvode) CVodeGetNumLinSolvSetups(d.cvode.get(), &s);
  return s;
}

void TimeIntegrator::restart(double t, double h) {
  Impl& d = *impl_;
  if (d.cvode) {
    long newton = 0, gmres = 0;
    iteration_counts(d.cb, newton, gmres);
    d.cb.newton_before = newton, d.cb.gmres_before = gmres;
    CVodeReInit(d.cvode.get(), t, d.y.get());
    CVodeSetInitStep(d.cvode.get(), h);
    d.cb.reuse_next = d.how.model_jacobian;
    d.cb.retries_left = d.krylov() ? kHandBackRetries : 0;
    d.factorizations_at_restart = d.cb.factorizations;
  } else {
    ERKStepReInit(d.erk.get(), rhs_callback, t, d.y.get());
    if (d.how.stepper != Stepper::ExplicitFixed) ERKStepSetInitStep(d.erk.get(), h);
  }
}

const double* TimeIntegrator::y() const {
  return N_VGetArrayPointer(impl_->y.get());
}

bool TimeIntegrator::derivative(double t, double* out) {
  Impl& d = *impl_;
  if (steps() == 0) return false;
  if (!d.dky) d.dky = sundials::new_vector(N_VGetLength(d.y.get()), d.ctx);
  const int flag = d.cvode ? CVodeGetDky(d.cvode.get(), t, 1, d.dky.get())
                           : ERKStepGetDky(d.erk.get(), t, 1, d.dky.get());
  if (flag != 0) return false;
  std::copy_n(N_VGetArrayPointer(d.dky.get()), N_VGetLength(d.y.get()), out);
  return true;
}

bool TimeIntegrator::stopped() const {
  return impl_->cb.stopped;
}

IntegratorStats TimeIntegrator::stats() const {
  IntegratorStats s;
  if (void* mem = impl_->cvode.get()) {
    CVodeGetCurrentTime(mem, &s.t_reached);
    CVodeGetLastStep(mem, &s.last_step);
    CVodeGetCurrentStep(mem, &s.next_step);
    CVodeGetLastOrder(mem, &s.order);
    CVodeGetNumSteps(mem, &s.steps);
    CVodeGetNumErrTestFails(mem, &s.error_test_failures);
    CVodeGetNumNonlinSolvConvFails(mem, &s.convergence_failures);
  } else if (void* erk = impl_->erk.get()) {
    ERKStepGetCurrentTime(erk, &s.t_reached);
    ERKStepGetLastStep(erk, &s.last_step);
    ERKStepGetCurrentStep(erk, &s.next_step);
    ERKStepGetNumSteps(erk, &s.steps);
    ERKStepGetNumErrTestFails(erk, &s.error_test_failures);
  }
  return s;
}

const std::string& TimeIntegrator::message() const {
  return impl_->message;
}

const std::vector<double>& TimeIntegrator::jacobian_state() const {
  return impl_->cb.jac_state;
}

}  // namespace capsule::common
