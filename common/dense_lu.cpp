#include "common/dense_lu.hpp"

#include <stdexcept>
#include <string>

#ifdef CAPSULE_HAVE_LAPACK
extern "C" {
// Fortran LAPACK (column-major, as Eigen's default storage).
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_len);
}
#endif

namespace capsule::common {

#ifdef CAPSULE_HAVE_LAPACK

void DenseLu::compute(Eigen::MatrixXd a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("DenseLu: matrix not square");
  n_ = a.rows();
  lu_ = std::move(a);
  pivots_.assign(static_cast<std::size_t>(n_), 0);
  const int n = static_cast<int>(n_);
  int info = 0;
  dgetrf_(&n, &n, lu_.data(), &n, pivots_.data(), &info);
  // info > 0: an exactly zero pivot. Eigen's LU carries on with infinities; so do we (the
  // solve then returns non-finite values, which the callers test), rather than throw from
  // inside an integrator callback.
  if (info < 0) throw std::runtime_error("dgetrf: argument " + std::to_string(-info));
}

Eigen::MatrixXd DenseLu::solve_columns(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd x = b;
  const int n = static_cast<int>(n_), nrhs = static_cast<int>(b.cols());
  int info = 0;
  dgetrs_("N", &n, &nrhs, lu_.data(), &n, pivots_.data(), x.data(), &n, &info, 1);
  if (info < 0) throw std::runtime_error("dgetrs: argument " + std::to_string(-info));
  return x;
}

Eigen::VectorXd DenseLu::solve(const Eigen::Ref<const Eigen::VectorXd>& b) const {
  Eigen::VectorXd x = b;
  const int n = static_cast<int>(n_), nrhs = 1;
  int info = 0;
  dgetrs_("N", &n, &nrhs, lu_.data(), &n, pivots_.data(), x.data(), &n, &info, 1);
  if (info < 0) throw std::runtime_error("dgetrs: argument " + std::to_string(-info));
  return x;
}

const char* DenseLu::backend() {
  return "LAPACK (OpenBLAS)";
}

#else

void DenseLu::compute(Eigen::MatrixXd a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("DenseLu: matrix not square");
  n_ = a.rows();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(std::move(a));
  lu_ = lu.matrixLU();
  const auto& p = lu.permutationP().indices();
  pivots_.assign(p.data(), p.data() + p.size());
}

Eigen::MatrixXd DenseLu::solve_columns(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd x(b.rows(), b.cols());
  for (Eigen::Index i = 0; i < n_; ++i) x.row(pivots_[static_cast<std::size_t>(i)]) = b.row(i);
  lu_.triangularView<Eigen::UnitLower>().solveInPlace(x);
  lu_.triangularView<Eigen::Upper>().solveInPlace(x);
  return x;
}

Eigen::VectorXd DenseLu::solve(const Eigen::Ref<const Eigen::VectorXd>& b) const {
  return solve_columns(Eigen::MatrixXd(b)).col(0);
}

const char* DenseLu::backend() {
  return "Eigen";
}

#endif

}  // namespace capsule::common
