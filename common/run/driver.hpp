#pragma once
// The one run driver of both models (DESIGN section 12, STYLE rule 13): the integrator owns
// the loop, a model hands it functions (common/solvers/dynamics.hpp). The driver owns
// sampling, the outcome detector of section 8, progress lines, divergence handling, the
// history, the run folder's live files (history.csv appended at every sample, status.json)
// and the deterministic restart/checkpoint scheme; time stepping itself is the
// TimeIntegrator's (common/solvers/time_integrator.hpp).
//
// Checkpoints and exact resume: the integrator is restarted at the first sample after every
// `restart_steps` internal steps. A restart depends only on the trajectory, never on the wall
// clock, so a run resumed from the checkpoint written at a restart repeats the uninterrupted
// run bit for bit (at the same thread count).

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/physics/outcome.hpp"
#include "common/run/checkpoint.hpp"
#include "common/run/run_result.hpp"
#include "common/solvers/dynamics.hpp"
#include "common/solvers/time_integrator.hpp"

namespace capsule::common {

/// What the caller of a model's run decides; the same for both models.
struct RunControl {
  double sample_interval = 0.1;   // history and outcome checks, in ell / V
  double rtol = 0.0, atol = 0.0;  // 0 = the model's default
  bool implicit = true;           // adaptive steps: BDF (true) or explicit RK
  bool model_jacobian = true;     // axisym: false = CVODE's difference quotients
  OutcomeCriteria criteria;
  /// Called with a progress line about every 2 s of wall time.
  std::function<void(const std::string&)> progress;
  /// The run folder: history.csv, status.json and checkpoint.h5 appear here while the run
  /// goes on (summary.json and the results are written by write_run). Empty: no files.
  std::filesystem::path folder;
  /// Internal steps between integrator restarts (and checkpoints); 0 = the model's default.
  int restart_steps = 0;
  /// Simulated time between the state snapshots kept for result.h5 (0: none).
  double snapshot_interval = 0.0;
  /// `--steady`: the first guess of the solve (empty: the model's initial state) and what
  /// it is (e.g. the axisymmetric steady shape mapped onto the 3D mesh).
  std::vector<double> first_guess;
  std::string first_guess_name;
  /// The first guess is a state the flow reaches (the verified steady shape of a coarser
  /// mesh, interpolated): when the solve from it fails, time stepping starts there instead
  /// of at the initial shape (3D level 3 from t = 0 costs hours in the square pore).
  bool first_guess_is_flow_state = false;
  /// Whether the model's time stepping fits in memory (3D level 4: its dense BDF matrices need
  /// 49 GB, the steady solve's single-precision ones 8.7 GB). Without it `--steady` solves from
  /// first_guess and checks stability by the eigenvalues, and runs no verification and no
  /// time stepping to fall back on.
  bool time_stepping = true;
  /// 3D: time stepping by the Krylov route (LinearSolver::KrylovFloatLu) even where the dense
  /// matrices fit (bench and tests compare the two; a run uses it only where they do not).
  bool krylov_time_stepping = false;
  /// The stall watchdog's span: the wall seconds without an accepted step after which the
  /// run ends `stalled` (0: ten times the longest step so far, at least two minutes).
  double stall_seconds = 0.0;
  /// Confirms or rejects a steady verdict of the criterion at the state it accepted
  /// (steady_check() of steady_drive.hpp; empty: the criterion alone decides). After a
  /// rejection the run goes on, and the criterion is heard again after one window, then
  /// two, four, ... (each check is a steady solve). The verdict after max_steady_checks - 1
  /// rejections stands unconfirmed (steady, SteadyCheck::confirmed false, and why): a
  /// membrane whose steady solve does not converge (the axisymmetric tension-field law, not
  /// differentiable where it wrinkles) keeps the criterion's answer, flagged.
  std::function<SteadyCheck(const std::vector<double>& y, double t)> confirm_steady;
  int max_steady_checks = 5;
};

/// The memory a run may plan for: 0.8 of the machine's physical memory, in bytes.
double usable_memory_bytes();

/// A model's integration defaults, for what RunControl leaves at 0.
struct IntegrationDefaults {
  const char* label;
  double rtol, atol;
  int restart_steps;     // by mesh level
  long max_fixed_steps;  // explicit steps (a fixed --dt beyond this is refused up front)
  long max_bdf_steps;
  LinearSolver linear_solver;
};

/// The integration of a run: BDF (or explicit adaptive when control.implicit is false) when
/// dt is 0, a fixed explicit step otherwise; tolerances and restarts from control where set.
Integration integration(const IntegrationDefaults& d, double t_end, double dt,
                        const RunControl& control);

/// What the driver hands back to the model, which turns the final state into results.
struct DriverResult {
  Outcome outcome = Outcome::TimeLimit;
  double time = 0;
  long steps = 0, rhs_evaluations = 0;
  /// BDF: model Jacobians evaluated, and setups of the linear solver (each an LU of
  /// I - gamma J), in this process (a resumed run counts from its checkpoint).
  long jacobian_evaluations = 0, linear_setups = 0;
  double wall_seconds = 0;
  int checkpoints = 0;
  History history;
  std::vector<double> state;  // the final state (the last one reached, even if diverged)
  std::vector<Snapshot> snapshots;
  std::string note;                         // why the integrator gave up, if it did
  int interrupted_by = 0;                   // the signal that stopped the run (interrupt.hpp), or 0
  double steady_residual = NAN;             // the steady criterion's value over the last window
  std::optional<SteadyCheck> steady_check;  // the last check of a steady verdict, if any
};

/// Runs `m` from its initial state (or from checkpoint `from`) to its outcome. `scene_json`
/// is stored in every checkpoint, so that a resumed run knows its case.
DriverResult drive(Dynamics& m, const Integration& how, const RunControl& control,
                   const std::string& scene_json, const Checkpoint* from = nullptr);

/// The state fields of a RunResult that the driver decides (outcome, time, counters,
/// history, final state, note); NaN metrics for a diverged run.
void fill_from_driver(RunResult& r, DriverResult&& d);

}  // namespace capsule::common
