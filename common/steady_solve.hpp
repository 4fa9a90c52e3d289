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
// (steady_drive).

#include <functional>
#include <string>
#include <vector>

#include "common/driver.hpp"
#include "common/scene.hpp"

namespace capsule::common {

/// How the stability check finds the rightmost eigenvalues of the exact Jacobian: Davidson
/// (a few dozen right-hand sides; the Arnoldi when it does not converge) or only the Arnoldi
/// over GMRES solves (about 25 right-hand sides per Arnoldi step, 100-150 steps at 3D level 3).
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
  /// if the state has moved this far (max over the state, ell) since it was: 3D level 3,
  /// reference case, at step 5 (5.7e-3 away) GMRES failed in 120 iterations on the old J_p
  /// and needed 47 on a fresh one; at step 6 (2.7e-4 away) the old one needed 44, as the
  /// fresh one had (one Jacobian and LU fewer, 11 s).
  double refresh_distance = 1e-3;
  /// A J_p and its LU in GMRES iterations, per unknown: the LU grows as n^3, a right-hand
  /// side and J_p as about n^2, so the ratio as n. 3D level 3 (n = 7686): 11 s against
  /// 0.13 s an iteration, 85 = 0.011 n; level 4 (n = 30726): 300 s against 1.2 s, 250.
  double jacobian_cost = 0.011;
  StabilityMethod stability_method = StabilityMethod::Davidson;
  /// Keep the last model Jacobian in the result (SteadySolveResult::model_jacobian; n^2
  /// doubles, 470 MB at 3D level 3: off for the many solves of a branch continuation).
  bool keep_jacobian = false;
  std::function<void(const std::string&)> progress;
};

/// Solves G(y) = 0 from y0. The model must provide steady_drift.
SteadySolveResult solve_steady(Dynamics& m, const std::vector<double>& y0,
                               const SteadySolveOptions& o = {});

/// The stability check of steady_drive at the steady state y (G(y) = 0 at the model's Ca):
/// the eigenvalues of the linearised motion nearest the unstable half-plane.
SteadyStability steady_stability(Dynamics& m, const std::vector<double>& y,
                                 const SteadySolveOptions& o = {});

/// `--steady`: solve from y0 (name: the first guess), check stability, verify by a BDF run
/// of `verify_time` from the solution. The DriverResult is the verification run's (its history,
/// final state, outcome: steady when verified), or the solve's failure (outcome diverged, with
/// the reason in the note), or unstable_equilibrium (the state time stepping leaves).
DriverResult steady_drive(Dynamics& m, const Integration& how, const RunControl& control,
                          const std::string& scene_json, const std::vector<double>& y0,
                          const std::string& first_guess, SteadySolveReport& report,
                          const SteadySolveOptions& o = {});

/// The stability threshold of steady_drive (SteadySolveReport::stability_threshold), V / ell.
inline constexpr double kMarginalRate = 0.05;

/// Time-stepped before a steady solve that has no first guess, in ell / V.
inline constexpr double kFirstGuessTime = 2.0;

/// What a model's run calls: drive() (time stepping, or resuming `from`), or for a scene
/// with steady_solve steady_drive() from control.first_guess, or else from the state a BDF
/// run reaches at kFirstGuessTime; its report into `report`.
DriverResult drive_scene(Dynamics& m, const Integration& how, const RunControl& control,
                         const Scene& s, const Checkpoint* from,
                         std::optional<SteadySolveReport>& report);

}  // namespace capsule::common
