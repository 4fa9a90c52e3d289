#pragma once
// The residual of the steady solve (steady_solve.hpp), shared by the solver and the branch
// continuation (steady_branch.hpp); internal to common/.

#include <Eigen/Dense>
#include <vector>

#include "common/driver.hpp"

namespace capsule::common {

// Unit vectors of the neutral modes of the scene at y (orthonormalised).
inline std::vector<Eigen::VectorXd> neutral_basis(Dynamics& m, const Eigen::VectorXd& y) {
  std::vector<Eigen::VectorXd> basis;
  for (const auto& f : m.neutral_modes(y.data())) {
    Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(f.data(), y.size());
    for (const Eigen::VectorXd& u : basis) v -= u.dot(v) * u;
    if (v.norm() > 0) basis.push_back(v.normalized());
  }
  return basis;
}

// G(y) = dy/dt + drift: false when the state is outside the fluid or the model has no drift.
// Along a neutral mode (rotation about the axis of the circular pore) the discrete wall
// leaves a small constant drift (a slow rigid rotation, which the shape criterion of time
// stepping does not see): G leaves the motion along it out and pins its phase at y0's.
class SteadyResidual {
 public:
  SteadyResidual(Dynamics& m, const Eigen::VectorXd& y0)
      : m_(m), n_(m.state_size()), drift_(n_), y0_(y0), pins_(neutral_basis(m, y0)) {}
  bool operator()(const Eigen::VectorXd& y, Eigen::VectorXd& g) {
    g.resize(n_);
    if (!m_.rhs(y.data(), g.data()) || !m_.steady_drift(y.data(), drift_.data())) return false;
    for (const Eigen::VectorXd& u : neutral_basis(m_, y)) g -= u.dot(g) * u;
    g += drift_;
    for (const Eigen::VectorXd& u : pins_) g -= u.dot(y - y0_) * u;
    return g.allFinite();
  }
  /// J_p = the model's Jacobian plus the drift's (difference quotients: the drift is cheap,
  /// integrals over the surface, no boundary-integral solve).
  bool preconditioner_matrix(const Eigen::VectorXd& y, Eigen::MatrixXd& jp) {
    jp.resize(n_, n_);
    if (!m_.jacobian(y.data(), jp.data())) return false;
    if (m_.add_steady_drift_jacobian(y.data(), jp.data())) return jp.allFinite();
    Eigen::VectorXd d0(n_), d1(n_), yh = y;
    if (!m_.steady_drift(y.data(), d0.data())) return false;
    for (int j = 0; j < n_; ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(y[j]));
      yh[j] = y[j] + h;
      const bool ok = m_.steady_drift(yh.data(), d1.data());
      yh[j] = y[j];
      if (!ok) return false;
      jp.col(j) += (d1 - d0) / h;
    }
    return jp.allFinite();
  }
  Dynamics& model() { return m_; }

 private:
  Dynamics& m_;
  int n_;
  Eigen::VectorXd drift_, y0_;
  std::vector<Eigen::VectorXd> pins_;
};

}  // namespace capsule::common
