#pragma once
// The steady solver of the pore scenes (DESIGN section 12, `capsule run --steady`): the
// steady shape solved for directly instead of time-stepped to.
//
// Equations. The motion conserves the volume and the centroid (capsule frame, eq. 2.16),
// so the steady states of dy/dt form a family and dy/dt has identically zero directions.
// The solver works on G(y) = dy/dt + drift(y), the model's drift relaxing the volume to its
// initial value and the centroid to the origin at unit rate (Dynamics::steady_drift): G = 0
// exactly when the shape does not move, has the initial volume and its centroid at the
// origin. The capsule velocity is the frame's (the centroid velocity the model subtracts).
//
// Method: pseudo-transient continuation (Kelley & Keyes 1998, SIAM J. Numer. Anal. 35,
// 508), one Newton step per pseudo-time step,
//   (I / dtau - J) d = G(y),  y <- y + d,  dtau <- dtau ||G_old|| / ||G_new|| (SER),
// which follows the flow where the state is far from steady (small dtau: implicit Euler)
// and is Newton near it (dtau -> infinity); an accepted step never shortens the next.
// J d by difference quotients of G (Newton-Krylov: SUNDIALS' GMRES); preconditioner the LU
// of s I - J_p, J_p the model's own approximate Jacobian (the boundary-integral operator
// frozen at the shape; in 3D also without the wall) plus the drift's, s = max(1/dtau,
// shift_min). A step that fails (state outside the fluid, residual grown 4-fold, GMRES
// short of its tolerance) is retried at dtau = 1 / shift_min if dtau was above it, else with
// a fresh J_p if J_p was stale and GMRES failed, else with dtau / 4. GMRES is the flexible
// variant (the single-precision LU is not exactly linear). In the circular 3D pore the rigid
// rotation about the axis is left out of G and its phase pinned (Dynamics::neutral_modes; the
// discrete wall leaves a slow one).
//
// Newton does not care about stability. Stability: the rightmost eigenvalues of the exact J
// (Davidson, stability_davidson.hpp; or the dominant eigenvalues of the linearised implicit
// Euler step (I - J)^-1 by Spectra's Arnoldi over GMRES solves); then a verification run
// (common/run/steady_drive.hpp).

#include <Eigen/Core>
#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/solvers/dynamics.hpp"

namespace capsule::common {

/// The stability of a steady state: the rightmost eigenvalues of the exact Jacobian (first).
struct SteadyStability {
  std::vector<std::complex<double>> eigenvalues;
  double rightmost = NAN;                 // largest real part among them
  std::vector<double> least_stable_mode;  // its eigenvector (real part, max |.| = 1)
  std::string note;                       // what was computed, or why not
  double wall_seconds = NAN;              // the check's own time
};

struct SteadySolveResult {
  bool converged = false;
  std::string note;  // why the solve stopped
  /// Stopped because the residual wandered without a new lowest value (a G that kinks at the
  /// scale of the steps): another solve from a nearby state would wander as well.
  bool cycled = false;
  std::vector<double> state;  // the solution; unconverged, the iterate of lowest residual
  int pseudo_steps = 0, rejected_steps = 0, linear_iterations = 0;
  int jacobians = 0, factorizations = 0;
  long rhs_evaluations = 0;
  double residual = NAN;        // max |G|
  double shape_residual = NAN;  // Dynamics::normal_velocity of dy/dt there
  double wall_seconds = 0;
  SteadyStability stability;
  /// SteadySolveOptions::keep_jacobian: the model Jacobian d(dy/dt)/dy of the last
  /// preconditioner, evaluated at jacobian_state (an iterate near the solution), for the
  /// verification run's first step (a 3D Jacobian is dear: one fewer is worth keeping), in
  /// the single precision of the preconditioner. Null otherwise.
  std::shared_ptr<const Eigen::MatrixXf> model_jacobian;
  std::vector<double> jacobian_state;
};

/// How the stability check finds the rightmost eigenvalues of the exact Jacobian: Davidson
/// (a few dozen right-hand sides; the Arnoldi when it does not converge) or only the Arnoldi
/// over GMRES solves (a GMRES solve per Arnoldi step, and many steps: far dearer).
enum class StabilityMethod { Davidson, Arnoldi };

struct SteadySolveOptions {
  double tolerance = 1e-6;  // max |G| over the state components, in V (time stepping: 3e-4)
  int max_steps = 80;       // pseudo-time steps
  double dtau0 = 0.5;       // first pseudo-time step, ell / V
  double dtau_max = 1e8;
  double shift_min = 1e-2;  // preconditioner s >= shift_min (J_p may be singular)
  double forcing = 1e-2;    // GMRES: ||residual|| <= forcing ||G||
  int krylov_max = 60;
  /// After a GMRES solve of more than krylov_max / 2 iterations J_p is evaluated again only
  /// if the state has moved this far (max over the state, ell) since it was: nearer, the old
  /// J_p serves as well as a fresh one; much farther, GMRES can fail on it (3D level 3).
  double refresh_distance = 1e-3;
  /// A J_p and its LU in GMRES iterations, per unknown: the LU grows as n^3, a right-hand
  /// side and J_p as about n^2, so the ratio as n: calibrated at 3D level 3 (n = 7686), where
  /// they cost about 85 iterations (timings in docs/performance.md).
  double jacobian_cost = 0.011;
  StabilityMethod stability_method = StabilityMethod::Davidson;
  /// Keep the last model Jacobian in the result (SteadySolveResult::model_jacobian; n^2
  /// doubles, 470 MB at 3D level 3: off for the many solves of a branch continuation).
  bool keep_jacobian = false;
  /// Where time stepping will take over from a failed solve (a first guess from a coarser
  /// mesh): the run's shape tolerance. A solve whose lowest iterate moves slower than a third
  /// of it stops (cycled) once the residual rises threefold from there. 0: never.
  double settle_below = 0.0;
  std::function<void(const std::string&)> progress;
};

/// Solves G(y) = 0 from y0. The model must provide steady_drift.
SteadySolveResult solve_steady(Dynamics& m, const std::vector<double>& y0,
                               const SteadySolveOptions& o = {});

/// The stability check of steady_drive at the steady state y (G(y) = 0 at the model's Ca):
/// the eigenvalues of the linearised motion nearest the unstable half-plane.
SteadyStability steady_stability(Dynamics& m, const std::vector<double>& y,
                                 const SteadySolveOptions& o = {});

}  // namespace capsule::common
