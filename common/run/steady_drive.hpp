#pragma once
// `capsule run --steady` as a run (DESIGN section 12): the steady solve of
// common/solvers/steady_solve.hpp from a first guess, its stability check, a verification run
// of the time stepper from the solution, and the fallback to time stepping where the solve
// does not converge. The solver decides nothing about runs; this file does.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/physics/scene.hpp"
#include "common/run/driver.hpp"
#include "common/solvers/steady_solve.hpp"

namespace capsule::common {

/// `--steady`: solve from y0 (name: the first guess), check stability, verify by a BDF run
/// from the solution. The DriverResult is the verification run's (its history,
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

/// The largest relative change of L, L_a or v from a time-stepped steady state to the fixed
/// point near it that steady_check() confirms.
inline constexpr double kSteadyChange = 1e-3;

/// RunControl::confirm_steady for model m: the steady solve from the state the criterion
/// accepted, started as Newton (the state is near steady), with its stability check.
/// Confirmed when it converges to a linearly stable state (rightmost eigenvalue at most
/// kMarginalRate) whose L, L_a and v differ from the state's by at most kSteadyChange. The
/// time-stepped state stays the run's answer; the check says how far it is from the end.
std::function<SteadyCheck(const std::vector<double>&, double)> steady_check(Dynamics& m);

/// What a model's run calls: drive() (time stepping, or resuming `from`), or for a scene
/// with steady_solve steady_drive() from control.first_guess, or else from the state a BDF
/// run reaches at kFirstGuessTime; its report into `report`.
DriverResult drive_scene(Dynamics& m, const Integration& how, const RunControl& control,
                         const Scene& s, const Checkpoint* from,
                         std::optional<SteadySolveReport>& report);

}  // namespace capsule::common
