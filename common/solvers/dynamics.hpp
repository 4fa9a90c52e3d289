#pragma once
// What a model hands the solvers (DESIGN section 12, STYLE rule 13): the integrator owns the
// loop, a model hands it functions. The time integrator, the steady solve, the stability check
// and the branch continuation all work on this interface and know nothing of meshes.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace capsule::common {

/// One sample of a state: a row of history.csv. pressure_drop is NaN where there is no pore.
/// normal_velocity (set by the driver): Dynamics::normal_velocity of the state's motion.
struct SampleValues {
  double area, volume, length, axial_length, velocity, pressure_drop;
  double normal_velocity = 0.0;
};

/// The motion of a model. The state is a flat vector of state_size() doubles.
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
  /// double copy (3D level 4, where a double Jacobian and its set-up would not fit); false
  /// where the model has no such path (the caller then casts jacobian()).
  virtual bool jacobian_float(const double* /*y*/, float* /*jac*/) { return false; }
  /// The sample of state y, or nullopt when it is not admissible (the run has diverged).
  virtual std::optional<SampleValues> sample(const double* y) = 0;
  /// The shape residual of the steady criterion `shape`: the largest normal velocity of the
  /// membrane nodes in the capsule's frame, max |(ydot_i - v_O) . n_i|, in V, where ydot is
  /// the motion of state y: the integrator's derivative of its solution (the right-hand side
  /// at the interpolated state would amplify the integration error along the stiff modes).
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
  /// What may hold a state back, in words for a run's note (for instance the membrane node
  /// nearest the wall and its gap); empty where the model has nothing to say.
  virtual std::string describe_limits(const double* /*y*/) const { return {}; }
};

}  // namespace capsule::common
