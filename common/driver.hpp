#pragma once
// The one run driver of both models (DESIGN section 12, STYLE rule 13): the integrator owns
// the loop, a model hands it functions. The driver owns SUNDIALS (CVODE BDF with a model
// Jacobian, or ARKODE explicit RK, adaptive or at a fixed step), sampling, the outcome
// detector of section 8, progress lines, divergence handling, the history, the run folder's
// live files (history.csv appended at every sample, status.json) and the deterministic
// restart/checkpoint scheme.
//
// Checkpoints and exact resume: the integrator is restarted (ReInit from the interpolated
// state at a sample time, with the step it would have taken next) at the first sample after
// every `restart_steps` internal steps. A restart depends only on the trajectory, never on
// the wall clock, so a run resumed from the checkpoint written at a restart repeats the
// uninterrupted run bit for bit (at the same thread count). A restart keeps the model
// Jacobian in use (CVODE would evaluate a new one at its first step); the checkpoint
// stores the state it was evaluated at, and a resumed run evaluates it there again.

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/checkpoint.hpp"
#include "common/outcome.hpp"
#include "common/run_result.hpp"

namespace capsule::common {

/// One sample of a state: a row of history.csv. pressure_drop is NaN where there is no pore.
/// normal_velocity (set by the driver): Dynamics::normal_velocity of the state's motion.
struct SampleValues {
  double area, volume, length, axial_length, velocity, pressure_drop;
  double normal_velocity = 0.0;
};

/// What a model hands the driver. The state is a flat vector of state_size() doubles.
class Dynamics {
 public:
  virtual ~Dynamics() = default;
  virtual int state_size() const = 0;
  virtual std::vector<double> initial_state() const = 0;
  /// dy/dt. False for a state outside the fluid or a non-finite result: a recoverable
  /// failure (an adaptive integrator retries a smaller step; a fixed step diverges).
  virtual bool rhs(const double* y, double* ydot) = 0;
  /// d(dy/dt)/dy, column-major state_size()^2, into jac; false as for rhs.
  virtual bool jacobian(const double* y, double* jac) = 0;
  /// The same in single precision, for preconditioners, where the model builds it without a
  /// double copy (3D level 4: the double Jacobian and its set-up are 3 x 7.5 GB); false
  /// where the model has no such path (the caller then casts jacobian()).
  virtual bool jacobian_float(const double* /*y*/, float* /*jac*/) { return false; }
  /// The sample of state y, or nullopt when it is not admissible (the run has diverged).
  virtual std::optional<SampleValues> sample(const double* y) = 0;
  /// The shape residual of the steady criterion `shape`: the largest normal velocity of the
  /// membrane nodes in the capsule's frame, max |(ydot_i - v_O) . n_i|, in V, where ydot is
  /// the motion of state y: the integrator's derivative of its solution (the right-hand side
  /// at the interpolated state would amplify the integration error along the stiff modes:
  /// spikes of 1e-3 at a steady state, axisymmetric reference case).
  virtual double normal_velocity(const double* y, const double* ydot) = 0;
  /// Whether the state of the last sample may count for the outcome (entrance: only once the
  /// capsule is inside the tube).
  virtual bool counts_for_outcome() const { return true; }
  /// Steady solve (steady_solve.hpp): into drift, the field that relaxes the conserved
  /// quantities of the motion (volume, centroid) to their initial values at unit rate; false
  /// where the scene has no steady solve.
  virtual bool steady_drift(const double* /*y*/, double* /*drift*/) { return false; }
  /// d(drift)/dy = u v (u: state_size() x k, v: k x state_size(), k small: the drift acts
  /// on a few integrals of the shape); false: the solver takes difference quotients of
  /// steady_drift instead.
  virtual bool steady_drift_jacobian(const double* /*y*/, Eigen::MatrixXd& /*u*/,
                                     Eigen::MatrixXd& /*v*/) {
    return false;
  }
  /// Fields along which the model's Jacobian is neutral by a symmetry of the scene (rotation
  /// about the axis of the circular pore): left out of the stability check.
  virtual std::vector<std::vector<double>> neutral_modes(const double* /*y*/) { return {}; }
  /// Branch continuation (steady_branch.hpp): sets the capillary number of the motion; false
  /// where the model cannot change it in place.
  virtual bool set_ca(double /*ca*/) { return false; }
  virtual long rhs_evaluations() const = 0;
};

enum class Stepper { Bdf, ExplicitAdaptive, ExplicitFixed };
/// How the BDF's Newton iteration solves with I - gamma J: SUNDIALS' dense LU, the blocked LU
/// (FloatLu), or GMRES preconditioned by the single-precision LU of I - gamma J, the Jacobian
/// itself kept in single precision (3D level 4, where the dense route's double matrices need
/// 49 GB: this one 2 n^2 floats, 7.6 GB).
enum class LinearSolver { SundialsDense, BlockedLu, KrylovFloatLu };

/// How to integrate: set by the model's run function from the scene.
struct Integration {
  std::string label;  // "axisym" or "3d": progress lines
  Stepper stepper = Stepper::Bdf;
  LinearSolver linear_solver = LinearSolver::SundialsDense;
  bool model_jacobian = true;  // BDF: the model's Jacobian, else difference quotients
  double dt = 0.0;             // ExplicitFixed
  double rtol = 1e-5, atol = 1e-7;
  long max_steps = 200000;
  double t_end = 40.0;
  int restart_steps = 0;  // internal steps between restarts; 0 = never
  /// Adaptive steps: the first and the largest step, ell / V (0: the integrator's choice).
  double first_step = 0.0, max_step = 0.0;
  /// LinearSolver::KrylovFloatLu: what a fresh preconditioner (model Jacobian and its LU)
  /// costs, in GMRES iterations per unknown (0: renewed only when CVODE asks). The steady
  /// solve's calibration (SteadySolveOptions::jacobian_cost): each GMRES iteration is a
  /// right-hand side and a preconditioner solve in both.
  double preconditioner_cost = 0.0;
};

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
  /// Testing aid: the process kills itself (SIGKILL) after writing this many checkpoints.
  int kill_after_checkpoints = 0;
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
  std::string note;              // why the integrator gave up, if it did
  double steady_residual = NAN;  // the steady criterion's value over the last window
};

/// Runs `m` from its initial state (or from checkpoint `from`) to its outcome. `scene_json`
/// is stored in every checkpoint, so that a resumed run knows its case.
DriverResult drive(Dynamics& m, const Integration& how, const RunControl& control,
                   const std::string& scene_json, const Checkpoint* from = nullptr);

/// The state fields of a RunResult that the driver decides (outcome, time, counters,
/// history, final state, note); NaN metrics for a diverged run.
void fill_from_driver(RunResult& r, DriverResult&& d);

}  // namespace capsule::common
