#include "common/steady_solve.hpp"

#include "common/dense_lu.hpp"
#include "common/stability_davidson.hpp"
#include "common/steady_residual.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spfgmr.h>

#include <Spectra/GenEigsSolver.h>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace capsule::common {

namespace {

using Clock = std::chrono::steady_clock;
using Eigen::VectorXd;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// SUNDIALS' flexible GMRES on (I / dtau - J) d = G, J d by difference quotients of G at y,
// right-preconditioned by the LU of (s I - J_p). Flexible (SPFGMR keeps the preconditioned
// vectors and returns d as their combination) because the single-precision LU is linear
// only to its rounding times the condition number: plain GMRES applies it once more to the
// combined Krylov vector, and at 3D level 4 (residual 1e-5, a step 300 times ||G||, mostly
// along nearly neutral modes) the true linear residual was then 10 times the one GMRES
// reported (1.9e-5 against 1.9e-6; with a double LU 2.1e-6, with SPFGMR 2.3e-6). At level 3
// the same 171 iterations, the last steps' residuals as reported (2.26e-6, was 3.39e-6).
class KrylovStep {
 public:
  KrylovStep(SteadyResidual& g, int n, int krylov_max) : g_(g), n_(n) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create");
    x_ = N_VNew_Serial(n, ctx_);
    b_ = N_VNew_Serial(n, ctx_);
    ls_ = SUNLinSol_SPFGMR(x_, SUN_PREC_RIGHT, krylov_max, ctx_);
    SUNLinSol_SPFGMRSetMaxRestarts(ls_, 1);
    SUNLinSolSetATimes(ls_, this, &KrylovStep::atimes);
    SUNLinSolSetPreconditioner(ls_, this, nullptr, &KrylovStep::psolve);
    SUNLinSolInitialize(ls_);
  }
  ~KrylovStep() {
    SUNLinSolFree(ls_);
    N_VDestroy(b_);
    N_VDestroy(x_);
    SUNContext_Free(&ctx_);
  }
  KrylovStep(const KrylovStep&) = delete;
  KrylovStep& operator=(const KrylovStep&) = delete;

  // In single precision (FloatLu): a preconditioner, half the time and memory of double.
  void factor(const Eigen::MatrixXf& jp, double shift) {
    lu_.compute_shifted(jp, 1.0, shift);
    shift_ = shift;
  }
  double shift() const { return shift_; }
  /// (s I - J_p)^-1 r with the last factorization.
  VectorXd precondition(const VectorXd& r) const { return lu_.solve(r); }
  SteadyResidual& residual() { return g_; }
  /// d for the state y (with G(y) = g); false when GMRES did not reach the tolerance.
  bool solve(const VectorXd& y, const VectorXd& g, double dtau, double tol, VectorXd& d) {
    return solve(y, g, g, dtau, tol, d);
  }
  /// (I / dtau - J) d = b at the state y with G(y) = g.
  bool solve(const VectorXd& y, const VectorXd& g, const VectorXd& b, double dtau, double tol,
             VectorXd& d) {
    y_ = &y, g0_ = &g, dtau_ = dtau, eval_failed_ = false;
    std::copy_n(b.data(), n_, N_VGetArrayPointer(b_));
    N_VConst(0.0, x_);
    const int flag = SUNLinSolSolve(ls_, nullptr, x_, b_, tol);
    iterations_ += SUNLinSolNumIters(ls_);
    d = Eigen::Map<const VectorXd>(N_VGetArrayPointer(x_), n_);
    const bool usable = !eval_failed_ && d.allFinite();
    reduced_ = usable && flag == SUNLS_RES_REDUCED;
    return usable && flag == SUNLS_SUCCESS;
  }
  /// The last solve did not reach its tolerance but reduced the linear residual.
  bool reduced() const { return reduced_; }
  int iterations() const { return iterations_; }
  int last_iterations() const { return SUNLinSolNumIters(ls_); }

 private:
  static int atimes(void* data, N_Vector v, N_Vector z) {
    auto* self = static_cast<KrylovStep*>(data);
    const Eigen::Map<const VectorXd> vv(N_VGetArrayPointer(v), self->n_);
    Eigen::Map<VectorXd> zz(N_VGetArrayPointer(z), self->n_);
    const double vn = vv.norm();
    if (vn == 0.0) return zz.setZero(), 0;
    const double h = 1e-7 * (1.0 + self->y_->norm()) / vn;
    self->gh_.resize(self->n_);
    if (!self->g_(*self->y_ + h * vv, self->gh_)) return self->eval_failed_ = true, 1;
    zz = vv / self->dtau_ - (self->gh_ - *self->g0_) / h;
    return 0;
  }
  static int psolve(void* data, N_Vector r, N_Vector z, sunrealtype, int) {
    auto* self = static_cast<KrylovStep*>(data);
    Eigen::Map<VectorXd>(N_VGetArrayPointer(z), self->n_) =
        self->lu_.solve(Eigen::Map<const VectorXd>(N_VGetArrayPointer(r), self->n_));
    return 0;
  }

  SteadyResidual& g_;
  int n_;
  SUNContext ctx_ = nullptr;
  N_Vector x_ = nullptr, b_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  FloatLu lu_;
  double shift_ = 0;
  const VectorXd* y_ = nullptr;
  const VectorXd* g0_ = nullptr;
  VectorXd gh_;
  double dtau_ = 1;
  bool eval_failed_ = false, reduced_ = false;
  int iterations_ = 0;
};

// Spectra's operator: the implicit Euler step of the linearised motion about the steady
// state y, x -> (I - dtau J)^-1 x, with the exact J (difference quotients of G, GMRES), the
// modes neutral by symmetry projected out. Its eigenvalues mu = 1 / (1 - dtau lambda) exceed
// 1 in modulus exactly for the lambda inside the disc |1 - dtau lambda| < 1, all of which
// have Re lambda > 0: an unstable state shows as |mu| > 1 whatever J_p (the preconditioner,
// which leaves out the shape dependence of the operator) says.
class LinearisedStep {
 public:
  using Scalar = double;
  LinearisedStep(KrylovStep& k, const VectorXd& y, const VectorXd& g, double dtau,
                 std::vector<VectorXd> neutral)
      : k_(k), y_(y), g_(g), dtau_(dtau), neutral_(std::move(neutral)) {}
  Eigen::Index rows() const { return y_.size(); }
  Eigen::Index cols() const { return y_.size(); }
  void perform_op(const double* x, double* out) const {
    VectorXd b = Eigen::Map<const VectorXd>(x, rows()) / dtau_, d;
    project(b);
    if (!k_.solve(y_, g_, b, dtau_, 1e-6 * std::max(b.norm(), 1e-300), d)) failed_ = true;
    project(d);
    Eigen::Map<VectorXd>(out, rows()) = d;
    ++ops_;
  }
  bool failed() const { return failed_; }
  int ops() const { return ops_; }

 private:
  void project(VectorXd& v) const {
    for (const VectorXd& u : neutral_) v -= u.dot(v) * u;
  }
  KrylovStep& k_;
  const VectorXd &y_, &g_;
  double dtau_;
  std::vector<VectorXd> neutral_;
  mutable bool failed_ = false;
  mutable int ops_ = 0;
};

// The eigenvalues of the linearised motion about y nearest the unstable half-plane (the
// dominant ones of the implicit Euler step, dtau = 1) by Arnoldi over GMRES solves.
SteadyStability stability_arnoldi(KrylovStep& k, const VectorXd& y, const VectorXd& g,
                                  const std::vector<VectorXd>& neutral) {
  SteadyStability s;
  const double dtau = 1.0;
  const Eigen::Index n = y.size();
  LinearisedStep op(k, y, g, dtau, neutral);  // neutral: orthonormal (neutral_basis)
  // Only the sign of the rightmost real part matters: a few eigenvalues to 1e-4 (each
  // operation is a GMRES solve, about 25 right-hand sides in 3D). A subspace of 20: the
  // tension-field membrane has a cluster of nearly neutral modes (mu near 1), which a
  // subspace of 10 separated only after 155 operations at level 3 (23 min).
  const Eigen::Index nev = std::min<Eigen::Index>(3, n - 2), ncv = std::min<Eigen::Index>(20, n);
  Spectra::GenEigsSolver<LinearisedStep> eigs(op, nev, ncv);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 30, 1e-4);
  if (eigs.info() != Spectra::CompInfo::Successful || op.failed()) {
    s.note = op.failed() ? "GMRES failed in the stability check"
                         : "Arnoldi (Spectra) did not converge in 30 restarts";
    return s;
  }
  const Eigen::VectorXcd mu = eigs.eigenvalues();
  const Eigen::MatrixXcd vectors = eigs.eigenvectors();
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    const std::complex<double> lambda = (1.0 - 1.0 / mu[i]) / dtau;
    s.eigenvalues.push_back(lambda);
    if (!(lambda.real() <= s.rightmost)) {
      s.rightmost = lambda.real();
      VectorXd v = vectors.col(i).real();
      if (v.norm() < 1e-8) v = vectors.col(i).imag();
      v /= v.cwiseAbs().maxCoeff();
      s.least_stable_mode.assign(v.data(), v.data() + n);
    }
  }
  std::sort(s.eigenvalues.begin(), s.eigenvalues.end(),
            [](auto a, auto b) { return a.real() > b.real(); });
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "the %d dominant eigenvalues of the linearised implicit Euler step (dtau = 1, "
                "exact Jacobian by GMRES, Arnoldi: %d steps), %zu neutral mode(s) projected out",
                static_cast<int>(mu.size()), op.ops(), neutral.size());
  s.note = buf;
  return s;
}

// The rightmost eigenvalues of the exact J at y (k holds the LU of I - J_p): by Davidson
// (stability_davidson.hpp, a few dozen right-hand sides), or by the Arnoldi above when
// Davidson does not converge or when asked for.
SteadyStability stability(KrylovStep& k, const VectorXd& y, const VectorXd& g,
                          const std::vector<VectorXd>& neutral, StabilityMethod method) {
  if (method == StabilityMethod::Arnoldi) return stability_arnoldi(k, y, g, neutral);
  const double ynorm = y.norm();
  const LinearMap jv = [&](const VectorXd& v, VectorXd& out) {
    const double h = 1e-7 * (1.0 + ynorm) / v.norm();
    VectorXd gh;
    if (!k.residual()(y + h * v, gh)) return false;
    out = (gh - g) / h;
    return true;
  };
  const LinearMap pv = [&](const VectorXd& r, VectorXd& out) {
    out = k.precondition(r);
    return out.allFinite();
  };
  const DavidsonResult d = rightmost_eigenvalues(jv, pv, neutral, static_cast<int>(y.size()));
  if (!d.converged) {
    SteadyStability s = stability_arnoldi(k, y, g, neutral);
    s.note = d.note + "; then " + s.note;
    return s;
  }
  SteadyStability s;
  s.eigenvalues = d.eigenvalues;
  s.rightmost = d.eigenvalues.front().real();
  s.least_stable_mode.assign(d.least_stable_mode.data(),
                             d.least_stable_mode.data() + d.least_stable_mode.size());
  char buf[280];
  std::snprintf(buf, sizeof buf,
                "the %zu rightmost eigenvalues of the exact Jacobian (Davidson preconditioned by "
                "s I - J_p, s = %.2g: %d right-hand sides, Ritz residual %.1e), %zu neutral "
                "mode(s) projected out",
                d.eigenvalues.size(), k.shift(), d.products, d.residual, neutral.size());
  s.note = buf;
  return s;
}

}  // namespace

namespace {

// One solve: the pseudo-time loop of solve_steady and what it keeps between steps.
class SteadySolver {
 public:
  SteadySolver(Dynamics& m, const std::vector<double>& y0, const SteadySolveOptions& o)
      : m_(m),
        o_(o),
        n_(m.state_size()),
        rhs_before_(m.rhs_evaluations()),
        y_(Eigen::Map<const VectorXd>(y0.data(), n_)),
        g_(m, y_),
        krylov_(g_, n_, o.krylov_max) {}

  SteadySolveResult run() {
    if (!g_(y_, gy_)) return finish(false, "the first guess is outside the fluid (or no drift)");
    for (;;) {
      const double res = gy_.cwiseAbs().maxCoeff();
      progress(res);
      if (res <= o_.tolerance) return finish(true, "converged");
      if (r_.pseudo_steps == 0) first_ = res;
      // Stalled: a third of the steps without a hundredfold fall (the 3D reference case from the
      // axisymmetric shape: 80 steps, 141 s at level 2, residual 1.3 -> 7e-2 at step 26).
      const bool stalled = r_.pseudo_steps >= o_.max_steps / 3 && res > 0.01 * first_;
      if (r_.pseudo_steps >= o_.max_steps || stalled) {
        char note[160];
        std::snprintf(note, sizeof note,
                      "no convergence in %d pseudo-time steps (residual %.2e > %.1e%s)",
                      r_.pseudo_steps, res, o_.tolerance, stalled ? ", stalled" : "");
        return finish(false, note);
      }
      if (dtau_ < 1e-6)
        return finish(false, "pseudo-time step below 1e-6: no path to a steady state");
      if (!precondition()) return finish(false, "the model Jacobian failed");
      step();
    }
  }

 private:
  // The preconditioner for this step: J_p again when it has gone stale (renew_jacobian), a
  // new LU when the shift moved by more than 3x.
  bool precondition() {
    const double shift = std::max(1.0 / dtau_, o_.shift_min);
    if (jp_.size() == 0 || renew_jacobian()) {
      const auto begun = Clock::now();
      if (!g_.preconditioner_matrix(y_, jp_)) return false;
      jp_state_ = y_;
      ++r_.jacobians, fresh_ = true;
      const double built = seconds_since(begun);
      krylov_.factor(jp_, shift), ++r_.factorizations;
      report_setup("Jacobian J_p", built, begun);
    } else if (shift > 3.0 * krylov_.shift() || shift < krylov_.shift() / 3.0) {
      const auto begun = Clock::now();
      krylov_.factor(jp_, shift), ++r_.factorizations;
      report_setup("", 0.0, begun);
    }
    return true;
  }

  // J_p again when the last GMRES solve needed many iterations, the state has moved by more
  // than refresh_distance since J_p, and that solve's iterations, over the four solves a J_p
  // typically serves, cost more than a new J_p and its LU (SteadySolveOptions::
  // jacobian_cost; counted, not timed, so that a run does not depend on the machine's load).
  // 3D level 3: renewed at step 4 (38 iterations against 85) as before; not renewing there
  // had cost 73 iterations and 11 s. Level 4: not renewed at steps 2 and 5 (35 and 39
  // iterations against 340), which had cost 600 s.
  bool renew_jacobian() const {
    const int last = krylov_.last_iterations();
    if (fresh_ || last <= o_.krylov_max / 2) return false;
    if ((y_ - jp_state_).cwiseAbs().maxCoeff() <= o_.refresh_distance) return false;
    return 4.0 * last > o_.jacobian_cost * n_;
  }

  // A progress line for a new preconditioner (3D level 4: J_p about a minute, its LU 95 s).
  void report_setup(const char* what, double built, Clock::time_point begun) const {
    if (!o_.progress) return;
    char line[160];
    if (*what)
      std::snprintf(line, sizeof line, "steady: %s %.0f s, LU of s I - J_p (s = %.2g) %.0f s", what,
                    built, krylov_.shift(), seconds_since(begun) - built);
    else
      std::snprintf(line, sizeof line, "steady: LU of s I - J_p (s = %.2g) %.0f s", krylov_.shift(),
                    seconds_since(begun));
    o_.progress(line);
  }

  // One pseudo-time step, or its rejection (dtau brought back to 1 / shift_min first, then a
  // stale preconditioner renewed, then the step shortened).
  void step() {
    const bool solved = krylov_.solve(y_, gy_, dtau_, o_.forcing * gy_.norm(), d_);
    // A GMRES solve that stopped short of its tolerance but reduced the linear residual still
    // gives a step, taken only if it lowers ||G|| (inexact Newton).
    const bool partial = !solved && krylov_.reduced();
    bool accepted = false;
    if (solved || partial) {
      yn_ = y_ + d_;
      accepted = g_(yn_, gn_) && gn_.norm() <= (solved ? 4.0 : 1.0) * gy_.norm();
    }
    if (!accepted) {
      ++r_.rejected_steps;
      // Beyond dtau = 1 / shift_min the operator's shift 1 / dtau is below the
      // preconditioner's, and on the modes with |lambda| < shift_min (nearly neutral ones, where
      // J_p, without the shape dependence of the operator, is worst) the step grows up to
      // dtau ||G|| and leaves the range where J describes G: back to that dtau first, before a
      // J_p (3D level 4, residual 1.1e-5, dtau 3.8e5: a step of 1.6e-2 for ||G|| 5.6e-5, GMRES
      // failed in 120 iterations and the full step raised ||G|| 6-fold; dtau 100: a step of
      // 6e-4 in 53 iterations, residual 2e-7). Not a cap on dtau: at level 3 the solution has
      // an eigenvalue +0.008, which pseudo-time steps below 2 / 0.008 follow away from it.
      if (dtau_ > 1.0 / o_.shift_min)
        dtau_ = 1.0 / o_.shift_min;
      else if (!solved && !fresh_)
        jp_.resize(0, 0);
      else
        dtau_ /= 4.0;
      return;
    }
    ++r_.pseudo_steps;
    // SER, but an accepted step never shortens the next one: where the residual grows along
    // the flow itself (a/R = 0.7, Ca = 0.01: a rear dimple forming after t = 2), plain SER
    // shrank dtau step by step and the solve crawled along the transient.
    dtau_ = std::min(o_.dtau_max, dtau_ * std::clamp(gy_.norm() / gn_.norm(), 1.5, 10.0));
    y_.swap(yn_), gy_.swap(gn_);
    fresh_ = false;
  }

  void progress(double res) const {
    if (!o_.progress) return;
    char line[200];
    std::snprintf(line, sizeof line,
                  "steady: step %d, residual %.2e, dtau %.2e, %d GMRES iterations, %.0f s",
                  r_.pseudo_steps, res, dtau_, krylov_.iterations(), seconds_since(start_));
    o_.progress(line);
  }

  SteadySolveResult finish(bool converged, const std::string& note) {
    r_.converged = converged, r_.note = note;
    r_.state.assign(y_.data(), y_.data() + n_);
    r_.residual = gy_.size() ? gy_.cwiseAbs().maxCoeff() : NAN;
    VectorXd ydot(n_);
    r_.shape_residual =
        m_.rhs(y_.data(), ydot.data()) ? m_.normal_velocity(y_.data(), ydot.data()) : NAN;
    r_.linear_iterations = krylov_.iterations();
    if (converged) {
      // A first guess that is already converged has no preconditioner yet.
      if (jp_.size() == 0 && g_.preconditioner_matrix(y_, jp_)) jp_state_ = y_, ++r_.jacobians;
      if (jp_.size() == 0) {
        r_.stability.note = "the model Jacobian failed at the solution";
      } else {
        // The last factorization, whatever its shift, preconditions the stability check:
        // at 3D level 3 with s = 0.01 Davidson needed 82 right-hand sides, with a new LU at
        // s = 1 79 (rightmost 0.0080 and 0.0077, Ritz residuals 3e-3 and 5e-3); at level 4
        // that LU costs 95 s.
        if (r_.factorizations == 0) krylov_.factor(jp_, 1.0), ++r_.factorizations;
        const auto checked = Clock::now();
        r_.stability = stability(krylov_, y_, gy_, neutral_basis(m_, y_), o_.stability_method);
        r_.stability.wall_seconds = seconds_since(checked);
        if (o_.progress) {
          char line[120];
          std::snprintf(line, sizeof line,
                        "steady: stability check, rightmost eigenvalue %.3g, %.0f s",
                        r_.stability.rightmost, r_.stability.wall_seconds);
          o_.progress(line);
        }
        if (o_.keep_jacobian) keep_model_jacobian();
      }
    }
    r_.rhs_evaluations = m_.rhs_evaluations() - rhs_before_;
    r_.wall_seconds = seconds_since(start_);
    return r_;
  }

  // J_p less the drift's Jacobian is the model's (in single precision: the BDF's Newton
  // iteration needs only an approximate Jacobian). Only where the model has D's factors
  // (else D came from difference quotients, which are not kept).
  void keep_model_jacobian() {
    Eigen::MatrixXd u, v;
    if (!m_.steady_drift_jacobian(jp_state_.data(), u, v)) return;
    SteadyResidual::add_product(u, v, jp_, -1.0);
    r_.model_jacobian = std::make_shared<const Eigen::MatrixXf>(std::move(jp_));
    r_.jacobian_state.assign(jp_state_.data(), jp_state_.data() + n_);
  }

  Dynamics& m_;
  const SteadySolveOptions& o_;
  const int n_;
  const long rhs_before_;
  const Clock::time_point start_ = Clock::now();
  VectorXd y_, gy_, yn_, gn_, d_;
  SteadyResidual g_;
  KrylovStep krylov_;
  Eigen::MatrixXf jp_;  // J_p in single precision: only the preconditioner's
  VectorXd jp_state_;   // where J_p was evaluated
  SteadySolveResult r_;
  double dtau_ = o_.dtau0;
  double first_ = 0;    // the residual of the first guess
  bool fresh_ = false;  // J_p evaluated at the current state
};

}  // namespace

SteadySolveResult solve_steady(Dynamics& m, const std::vector<double>& y0,
                               const SteadySolveOptions& o) {
  return SteadySolver(m, y0, o).run();
}

SteadyStability steady_stability(Dynamics& m, const std::vector<double>& y0,
                                 const SteadySolveOptions& o) {
  const VectorXd y = Eigen::Map<const VectorXd>(y0.data(), m.state_size());
  SteadyResidual g(m, y);
  VectorXd gy;
  Eigen::MatrixXf jp;
  SteadyStability s;
  if (!g(y, gy) || !g.preconditioner_matrix(y, jp)) {
    s.note = "the state is outside the fluid, or the model Jacobian failed";
    return s;
  }
  KrylovStep k(g, m.state_size(), o.krylov_max);
  k.factor(jp, 1.0);
  const auto start = Clock::now();
  s = stability(k, y, gy, neutral_basis(m, y), o.stability_method);
  s.wall_seconds = seconds_since(start);
  return s;
}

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
  // Up to 1e-3 ell, above the BDF's own error over the run (a steady 3D level-2 state moved
  // 1.8e-4 in it), but small enough that the mode's own motion, |lambda| times the
  // perturbation, stays at 0.3 of the criterion's tolerance (the least stable mode can be
  // the drift's, at rate 1: axisym a/R 0.7, Ca 0.01).
  const double rate = std::max(std::abs(s.stability.rightmost), 1e-12);
  report.perturbation = std::min(1e-3, 0.3 * control.criteria.steady_tol / rate);
  std::vector<double> yv = s.state;
  for (std::size_t i = 0; i < yv.size() && i < s.stability.least_stable_mode.size(); ++i)
    yv[i] += report.perturbation * s.stability.least_stable_mode[i];
  StartingAt from(m, yv, std::move(report.solve.model_jacobian));
  Integration hv = how;
  // The window plus three samples: the criterion may leave out the first ones, where the
  // perturbation's part off the mode (the mode is a Ritz vector) decays within the first
  // step (3D level 3: normal velocity 2e-4 at t = 0.1, 4e-5 after).
  hv.t_end = control.criteria.steady_window + 3.0 * control.sample_interval;
  hv.restart_steps = 0;  // no checkpoints: a verification run is redone, not resumed
  // Steps of one sample interval from the first: from a steady state the integrator's own
  // first step is small and grows step by step, each step a new LU of I - gamma J (4-5 s at
  // 3D level 3; five of them in 1.2 time units). Capped steps only add accuracy.
  hv.first_step = hv.max_step = control.sample_interval;
  DriverResult d = drive(from, hv, control, scene_json);
  report.verification = std::string(outcome_name(d.outcome));
  report.verification_residual = d.steady_residual;
  report.verification_jacobians = d.jacobian_evaluations - (from.handed_over() ? 1 : 0);
  report.verification_factorizations = d.linear_setups;
  report.verification_seconds = d.wall_seconds;
  judge_verification(m, s.state, report, d);
  return timed(std::move(d));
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
  quiet.snapshot_interval = 0.0;
  // The solve polishes what the run reaches: ten times the criterion's tolerance is enough
  // (the 3D reference case, level 2, hovers at 2-3e-4 from t = 12 on).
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
  if (report.solve.converged) return r;
  // No convergence from the state the flow reaches either: the answer is time stepping's, not
  // "diverged" (a/R 0.9, Ca 0.117, 3D level 2, tension-field: the solve stalled at 0.1 from a
  // state time stepping had nearly settled; above Ca_max the flow elongates). A run that stopped
  // early, at the loose tolerance or at kFirstGuessTime, is run again to the outcome by the
  // run's own criterion.
  const bool early =
      d.outcome == Outcome::Steady || (d.outcome == Outcome::TimeLimit && t_end < how.t_end);
  if (early && control.progress)
    control.progress("steady: no convergence from " + std::string(name) +
                     "; time stepping to the outcome by the run's criterion");
  DriverResult t = early ? drive(at, how, control, scene_to_json(s)) : d;
  t.note = "steady solve: " + report.solve.note + " from " + before + name +
           "; the outcome is time stepping's" + (t.note.empty() ? "" : "; " + t.note);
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
    // LU, 95 s at 3D level 4).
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
  // continuation alone wandered: a/R = 0.9, Ca = 0.01, 80 steps without converging).
  if (control.first_guess.empty())
    return solve_from_time_stepping(m, how, control, s, kFirstGuessTime, "", *report, o);
  DriverResult d = steady_drive(m, how, control, scene_to_json(s), control.first_guess,
                                control.first_guess_name, *report, o);
  if (report->solve.converged && d.outcome != Outcome::UnstableEquilibrium) return d;
  // The given guess did not lead to a steady state (the 3D plain membrane buckles away from
  // the axisymmetric shape where it is compressed), or led to one time stepping leaves (3D
  // level 2, tension-field, a/R 0.9, Ca 0.08: rightmost eigenvalue +0.12 near the
  // axisymmetric shape): time stepping to the run's own outcome, then the solve from there
  // (3D level 2, a/R 1.1, Ca 0.05: steady at t = 12.1, then 6 steps).
  char unstable[96];
  std::snprintf(unstable, sizeof unstable,
                "an equilibrium time stepping leaves, rightmost eigenvalue %.3g",
                report->solve.stability.rightmost);
  const std::string before =
      "after " +
      std::string(report->solve.converged ? unstable
                                          : "no convergence (" + report->solve.note + ")") +
      " from " + control.first_guess_name + ": ";
  // From a coarser mesh's steady shape the time stepping starts there (the time in the
  // history is then counted from it), from the axisymmetric shape at the initial one (an
  // unbuckled equilibrium is left only slowly: it is no state of the flow).
  const bool from_guess = control.first_guess_is_flow_state;
  if (control.progress)
    control.progress("steady: " + before + "time stepping to the outcome" +
                     (from_guess ? " from the first guess" : ""));
  return solve_from_time_stepping(m, how, control, s, how.t_end,
                                  before + (from_guess ? "time stepping from it: " : ""), *report,
                                  o, from_guess ? control.first_guess : std::vector<double>{});
}

}  // namespace capsule::common
