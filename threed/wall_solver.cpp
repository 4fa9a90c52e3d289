#include "threed/wall_solver.hpp"

#include <cmath>
#include <numbers>
#include <numeric>

namespace capsule::threed {

using std::numbers::pi;

namespace {

Eigen::Matrix3d turn_about_z(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

int WallSolver::sectors_of(const FlatMesh& w) {
  const bool ok =
      w.rotations > 1 && w.ring > 0 && w.ring % w.rotations == 0 && w.nodes() % w.ring == 0;
  return ok ? w.rotations : 1;
}

double WallSolver::factor_bytes(double unknowns, int sectors) {
  if (sectors <= 1) return 8.0 * unknowns * unknowns;
  const double c = unknowns / sectors;
  const int blocks = sectors / 2 + 1, real = sectors % 2 == 0 ? 2 : 1;
  return 8.0 * c * c * (real + 4.0 * (blocks - real));
}

WallSolver::WallSolver(const FlatMesh& w) : m_(sectors_of(w)) {
  const int n = w.nodes(), per = n / m_;
  c_ = 3 * per;
  node_.resize(n);
  std::iota(node_.begin(), node_.end(), 0);
  if (m_ == 1) {
    block_.emplace_back(flat_self_matrix(w));
    turn_ = {Eigen::Matrix3d::Identity()};
    return;
  }
  // Sector J holds ring positions J * step .. (J + 1) * step - 1 of every ring.
  const int step = w.ring / m_, rings = n / w.ring;
  for (int J = 0; J < m_; ++J)
    for (int k = 0; k < rings; ++k)
      for (int j = 0; j < step; ++j) node_[J * per + k * step + j] = k * w.ring + J * step + j;
  for (int J = 0; J < m_; ++J) turn_.push_back(turn_about_z(2.0 * pi * J / m_));
  // w^(p J) for J < m, p <= m / 2: the transform's table, angles reduced mod 2 pi exactly.
  cos_.resize(m_, m_ / 2 + 1), sin_.resize(m_, m_ / 2 + 1);
  for (int J = 0; J < m_; ++J)
    for (int p = 0; p <= m_ / 2; ++p) {
      const double angle = 2.0 * pi * ((p * J) % m_) / m_;
      cos_(J, p) = std::cos(angle), sin_(J, p) = std::sin(angle);
    }
  // Sector 0's rows, each node's column block turned once into A~(M) = A[0, M] R_M.
  Eigen::MatrixXd rows = flat_self_rows(w, std::vector<int>(node_.begin(), node_.begin() + per));
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const int M = i / per, node = node_[i];
    rows.middleCols<3>(3 * node) = (rows.middleCols<3>(3 * node) * turn_[M]).eval();
  }
  for (int p = 0; p <= m_ / 2; ++p) {
    const bool real = p == 0 || 2 * p == m_;
    Eigen::MatrixXd re = Eigen::MatrixXd::Zero(c_, c_), im;
    if (!real) im = Eigen::MatrixXd::Zero(c_, c_);
    for (int M = 0; M < m_; ++M)
#pragma omp parallel for schedule(static)
      for (int b = 0; b < per; ++b) {
        const auto col = rows.middleCols<3>(3 * node_[M * per + b]);
        re.middleCols<3>(3 * b) += cos_(M, p) * col;
        if (!real) im.middleCols<3>(3 * b) += sin_(M, p) * col;
      }
    if (real) {
      block_.emplace_back(std::move(re));
    } else {
      Eigen::MatrixXd big(2 * c_, 2 * c_);
      big << re, -im, im, re;
      re.resize(0, 0), im.resize(0, 0);
      block_.emplace_back(std::move(big));
    }
  }
}

Eigen::VectorXd WallSolver::solve(const Eigen::VectorXd& b) const {
  if (m_ == 1) return block_[0].solve(b);
  const int per = c_ / 3;
  Eigen::MatrixXd ut(c_, m_);  // u~_J, column J
  for (int J = 0; J < m_; ++J)
    for (int a = 0; a < per; ++a)
      ut.col(J).segment<3>(3 * a) = turn_[J].transpose() * b.segment<3>(3 * node_[J * per + a]);
  Eigen::MatrixXd ft = Eigen::MatrixXd::Zero(c_, m_);
  Eigen::VectorXd rs(2 * c_);
  for (int p = 0; p <= m_ / 2; ++p) {
    const auto cs = cos_.col(p), sn = sin_.col(p);
    if (p == 0 || 2 * p == m_) {
      const Eigen::VectorXd x = block_[p].solve(ut * cs);
      ft.noalias() += x * cs.transpose();
    } else {
      // u^_p = sum_J u~_J w^(-p J); the pair p, m - p adds 2 Re(f^_p w^(p J)).
      rs << ut * cs, -(ut * sn);
      const Eigen::VectorXd x = block_[p].solve(rs);
      ft.noalias() += 2.0 * (x.head(c_) * cs.transpose() - x.tail(c_) * sn.transpose());
    }
  }
  Eigen::VectorXd f(b.size());
  for (int J = 0; J < m_; ++J)
    for (int a = 0; a < per; ++a)
      f.segment<3>(3 * node_[J * per + a]) = turn_[J] * ft.col(J).segment<3>(3 * a) / m_;
  return f;
}

}  // namespace capsule::threed
