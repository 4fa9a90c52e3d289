#include "common/solvers/steady_solve.hpp"

#include <sunlinsol/sunlinsol_spfgmr.h>

#include <Spectra/GenEigsSolver.h>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include "common/solvers/dense_lu.hpp"
#include "common/solvers/stability_davidson.hpp"
#include "common/solvers/steady_residual.hpp"
#include "common/solvers/sundials.hpp"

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
// combined Krylov vector, and its reported residual can then be far below the true one (at 3D
// level 4, along nearly neutral modes; see docs/method.md, decision records).
class KrylovStep {
 public:
  KrylovStep(SteadyResidual& g, int n, int krylov_max) : g_(g), n_(n) {
    ls_.reset(SUNLinSol_SPFGMR(x_.get(), SUN_PREC_RIGHT, krylov_max, ctx_.get()));
    SUNLinSol_SPFGMRSetMaxRestarts(ls_.get(), 1);
    SUNLinSolSetATimes(ls_.get(), this, &KrylovStep::atimes);
    SUNLinSolSetPreconditioner(ls_.get(), this, nullptr, &KrylovStep::psolve);
    SUNLinSolInitialize(ls_.get());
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
    std::copy_n(b.data(), n_, N_VGetArrayPointer(b_.get()));
    N_VConst(0.0, x_.get());
    const int flag = SUNLinSolSolve(ls_.get(), nullptr, x_.get(), b_.get(), tol);
    iterations_ += SUNLinSolNumIters(ls_.get());
    d = Eigen::Map<const VectorXd>(N_VGetArrayPointer(x_.get()), n_);
    const bool usable = !eval_failed_ && d.allFinite();
    reduced_ = usable && flag == SUNLS_RES_REDUCED;
    return usable && flag == SUNLS_SUCCESS;
  }
  /// The last solve did not reach its tolerance but reduced the linear residual.
  bool reduced() const { return reduced_; }
  int iterations() const { return iterations_; }
  int last_iterations() const { return SUNLinSolNumIters(ls_.get()); }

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
  sundials::Context ctx_ = sundials::new_context();
  sundials::Vector x_ = sundials::new_vector(n_, ctx_);
  sundials::Vector b_ = sundials::new_vector(n_, ctx_);
  sundials::LinearSolver ls_;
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
  // operation is a GMRES solve, a few dozen right-hand sides in 3D). A subspace of 20: the
  // tension-field membrane has a cluster of nearly neutral modes (mu near 1), which a
  // subspace of 10 separates only after many more operations.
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
      if (res < best_residual_) {
        best_residual_ = res, best_step_ = r_.pseudo_steps, best_ = y_;
        best_settled_ = settled();
      }
      // Stalled: a third of the steps without a hundredfold fall (as the 3D reference case from
      // the axisymmetric shape at level 2), or kNoProgressSteps without a new lowest residual
      // (the 3D tension-field membrane in the square pore at level 3, where G kinks at the
      // scale of the steps and the residual wanders between 5e-4 and 5e-2): not worth the
      // remaining steps.
      // Or a rise of kRise over a lowest iterate that time stepping would call
      // nearly steady (SteadySolveOptions::settle_below): time stepping from it is the short way.
      const bool cycled = r_.pseudo_steps - best_step_ >= kNoProgressSteps ||
                          (best_settled_ && res > kRise * best_residual_);
      const bool stalled = (r_.pseudo_steps >= o_.max_steps / 3 && res > 0.01 * first_) || cycled;
      if (r_.pseudo_steps >= o_.max_steps || stalled) {
        char note[200];
        std::snprintf(note, sizeof note,
                      "no convergence in %d pseudo-time steps (residual %.2e > %.1e%s; lowest "
                      "%.2e at step %d)",
                      r_.pseudo_steps, res, o_.tolerance, stalled ? ", stalled" : "",
                      best_residual_, best_step_);
        // The answer of a failed solve is its best iterate: a fallback to time stepping starts
        // there.
        if (best_.size() == n_ && best_step_ != r_.pseudo_steps) {
          y_.swap(best_);
          if (!g_(y_, gy_)) gy_.setConstant(NAN);
        }
        r_.cycled = cycled;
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
  bool renew_jacobian() const {
    const int last = krylov_.last_iterations();
    if (fresh_ || last <= o_.krylov_max / 2) return false;
    if ((y_ - jp_state_).cwiseAbs().maxCoeff() <= o_.refresh_distance) return false;
    return 4.0 * last > o_.jacobian_cost * n_;
  }

  // A progress line for a new preconditioner: at 3D level 4 J_p and its LU take minutes.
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
      // J_p. Not a cap on dtau: a weakly unstable eigenvalue lambda > 0 of the solution (3D
      // level 3) is followed away from it by pseudo-time steps below 2 / lambda.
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
    // the flow itself (a/R = 0.7, Ca = 0.01: a rear dimple forming), plain SER shrinks dtau step
    // by step and the solve crawls along the transient.
    dtau_ = std::min(o_.dtau_max, dtau_ * std::clamp(gy_.norm() / gn_.norm(), 1.5, 10.0));
    y_.swap(yn_), gy_.swap(gn_);
    fresh_ = false;
  }

  // With L and v of the iterate: where the residual stalls (a law that is not twice
  // differentiable), whether the metrics stand still says what the iterate is worth.
  void progress(double res) {
    if (!o_.progress) return;
    const std::optional<SampleValues> at = m_.sample(y_.data());
    char line[220];
    std::snprintf(line, sizeof line,
                  "steady: step %d, residual %.2e, dtau %.2e, L %.6f, v %.6f, %d GMRES "
                  "iterations, %.0f s",
                  r_.pseudo_steps, res, dtau_, at ? at->length : NAN, at ? at->velocity : NAN,
                  krylov_.iterations(), seconds_since(start_));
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
        // The last factorization, whatever its shift, preconditions the stability check: a new
        // LU at s = 1 gives the same eigenvalues for hardly fewer products, at the cost of an LU.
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
  double first_ = 0;  // the residual of the first guess
  // The iterate of lowest residual so far, and its step.
  VectorXd best_;
  double best_residual_ = INFINITY;
  int best_step_ = 0;
  // Steps since the lowest residual after which the solve has stalled: the 3D square pore at
  // level 2 recovers from a rise within 7 steps.
  static constexpr int kNoProgressSteps = 12;
  // The rise over a settled lowest iterate at which the solve stops (level 3, square pore,
  // tension-field membrane: from 4.6e-4 to 5.5e-3 in one step, then 11 more steps above it).
  static constexpr double kRise = 3.0;
  bool best_settled_ = false;

  // Whether the iterate moves slower than a third of settle_below (normal velocity of dy/dt).
  bool settled() {
    if (!(o_.settle_below > 0)) return false;
    VectorXd ydot(n_);
    return m_.rhs(y_.data(), ydot.data()) &&
           m_.normal_velocity(y_.data(), ydot.data()) <= o_.settle_below / 3.0;
  }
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

}  // namespace capsule::common
