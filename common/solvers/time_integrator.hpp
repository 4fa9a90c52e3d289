#pragma once
// Time stepping of a Dynamics (DESIGN section 12): CVODE's BDF with the model's Jacobian (a
// dense LU, a blocked single-precision LU, or flexible GMRES preconditioned by the LU of a
// single-precision Jacobian), or ARKODE's explicit Runge-Kutta, adaptive or at a fixed step.
// The run driver (common/run/driver.hpp) owns the loop; this class owns the SUNDIALS objects.
//
// Restarts: restart() re-initialises the integrator at the current state with the step it
// would have taken next, and keeps the model Jacobian in use (CVODE would evaluate a new one
// at its first step). A resumed run evaluates that Jacobian again at the state stored in the
// checkpoint, so that it repeats the uninterrupted run bit for bit.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/solvers/dynamics.hpp"

namespace capsule::common {

enum class Stepper { Bdf, ExplicitAdaptive, ExplicitFixed };
/// How the BDF's Newton iteration solves with I - gamma J: SUNDIALS' dense LU, the blocked LU
/// (FloatLu), or GMRES preconditioned by the single-precision LU of I - gamma J, the Jacobian
/// itself kept in single precision (3D level 4, where the dense route's double matrices do not
/// fit: this one needs 2 n^2 floats).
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
  /// BDF: polled at every right-hand side and Jacobian with the time of the last accepted
  /// step and the steps of the current segment; false stops the integration: advance()
  /// returns a failure flag and stopped() is true. (CVODE's own smallest step is not used for
  /// this: setting one changes its step-size choices.)
  std::function<bool(double t_reached, long steps)> keep_going;
};

/// What the integrator did in its current segment: the report of a stall or a failure.
struct IntegratorStats {
  double t_reached = 0.0;  // the last accepted step's time
  double last_step = 0.0;  // its size
  double next_step = 0.0;  // the step it tries next
  int order = 0;           // BDF order of the last step
  long steps = 0, error_test_failures = 0, convergence_failures = 0;
};

/// The SUNDIALS integrator of one run segment sequence (freed in reverse order of creation).
class TimeIntegrator {
 public:
  /// jacobian_state (a resumed run): the state of the Jacobian the checkpointed run was
  /// using, evaluated again here and used at the first step.
  TimeIntegrator(Dynamics& m, const Integration& how, double t0, const std::vector<double>& y0,
                 double first_step, const std::vector<double>& jacobian_state);
  ~TimeIntegrator();
  TimeIntegrator(const TimeIntegrator&) = delete;
  TimeIntegrator& operator=(const TimeIntegrator&) = delete;

  /// Advances to tout; t is set to the time reached. Returns the SUNDIALS flag.
  int advance(double tout, double& t);
  /// Steps since the last (re)start: the integrators count from zero after a ReInit.
  long steps() const;
  /// The step the integrator would take next.
  double next_step() const;
  /// Model Jacobians evaluated so far.
  long jacobian_evaluations() const;
  /// Setups of the linear solver since the last (re)start (BDF; 0 otherwise).
  long linear_setups() const;
  /// Restarts at (t, current state) with first step h, as a resumed run starts.
  void restart(double t, double h);
  const double* y() const;
  /// dy/dt of the integrator's solution at t (within the last step); false before the first.
  bool derivative(double t, double* out);
  /// Whether Integration::keep_going stopped the last advance().
  bool stopped() const;
  /// The counters and step sizes of the current segment.
  IntegratorStats stats() const;
  /// The integrator's last error message (why it gave up).
  const std::string& message() const;
  /// The state of the model Jacobian in use (empty before the first one).
  const std::vector<double>& jacobian_state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace capsule::common
