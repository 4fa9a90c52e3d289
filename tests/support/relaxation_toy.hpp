#pragma once
// A linear relaxation toy for the steady solve and the checks of the run driver: 12 unknowns,
// y_i' = r_i (c_i - y_i) with r_i = slowest + step * i and c_i = 1 + spread * i, from
// y_i(0) = start * c_i; a (zero) steady drift, so that the steady solve converges and its
// stability check and verification run follow. Its "length" (and axial length) is y_0, its
// velocity 1. It counts the right-hand sides and model Jacobians it evaluates.

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/solvers/dynamics.hpp"

namespace capsule::testing {

class LinearRelaxation final : public common::Dynamics {
 public:
  static constexpr int n = 12;  // the stability check's Arnoldi needs a few
  LinearRelaxation(double slowest, double step, double spread, double start)
      : slowest_(slowest), step_(step), spread_(spread), start_(start) {}
  double rate(int i) const { return slowest_ + step_ * i; }
  double fixed(int i) const { return 1.0 + spread_ * i; }
  int state_size() const override { return n; }
  std::vector<double> initial_state() const override {
    std::vector<double> y(n);
    for (int i = 0; i < n; ++i) y[i] = start_ * fixed(i);
    return y;
  }
  bool rhs(const double* y, double* ydot) override {
    ++rhs_;
    for (int i = 0; i < n; ++i) ydot[i] = rate(i) * (fixed(i) - y[i]);
    return true;
  }
  bool jacobian(const double*, double* jac) override {
    ++jacobians;
    std::fill_n(jac, n * n, 0.0);
    for (int i = 0; i < n; ++i) jac[i * n + i] = -rate(i);
    return true;
  }
  std::optional<common::SampleValues> sample(const double* y) override {
    return common::SampleValues{1.0, 1.0, y[0], y[0], 1.0, 0.0};
  }
  double normal_velocity(const double*, const double* ydot) override {
    double m = 0.0;
    for (int i = 0; i < n; ++i) m = std::max(m, std::abs(ydot[i]));
    return m;
  }
  bool steady_drift(const double*, double* drift) override {
    std::fill_n(drift, n, 0.0);
    return true;
  }
  bool steady_drift_jacobian(const double*, Eigen::MatrixXd& u, Eigen::MatrixXd& v) override {
    u = Eigen::MatrixXd::Zero(n, 1), v = Eigen::MatrixXd::Zero(1, n);  // the drift is zero
    return true;
  }
  long rhs_evaluations() const override { return rhs_; }
  int jacobians = 0;

 private:
  double slowest_, step_, spread_, start_;
  long rhs_ = 0;
};

}  // namespace capsule::testing
