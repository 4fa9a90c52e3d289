#include "common/dense_lu.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#ifdef CAPSULE_HAVE_LAPACK
extern "C" {
// Fortran LAPACK (column-major, as Eigen's default storage).
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_len);
void sgetrf_(const int* m, const int* n, float* a, const int* lda, int* ipiv, int* info);
void sgetrs_(const char* trans, const int* n, const int* nrhs, const float* a, const int* lda,
             const int* ipiv, float* b, const int* ldb, int* info, std::size_t trans_len);
}
#endif

namespace capsule::common {

void DenseLu::check_rows(Eigen::Index rows) const {
  if (rows != n_)
    throw std::invalid_argument("DenseLu: right-hand side of " + std::to_string(rows) +
                                " rows for a matrix of " + std::to_string(n_));
}

#ifdef CAPSULE_HAVE_LAPACK

void DenseLu::compute(Eigen::MatrixXd a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("DenseLu: matrix not square");
  n_ = a.rows();
  lu_ = std::move(a);
  pivots_.assign(static_cast<std::size_t>(n_), 0);
  const int n = static_cast<int>(n_), lda = std::max(1, n);
  int info = 0;
  dgetrf_(&n, &n, lu_.data(), &lda, pivots_.data(), &info);
  // info > 0: an exactly zero pivot. Eigen's LU carries on with infinities; so do we (the
  // solve then returns non-finite values, which the callers test), rather than throw from
  // inside an integrator callback.
  if (info < 0) throw std::runtime_error("dgetrf: argument " + std::to_string(-info));
}

Eigen::MatrixXd DenseLu::solve_columns(const Eigen::MatrixXd& b) const {
  check_rows(b.rows());
  Eigen::MatrixXd x = b;
  const int n = static_cast<int>(n_), nrhs = static_cast<int>(b.cols()), ld = std::max(1, n);
  int info = 0;
  dgetrs_("N", &n, &nrhs, lu_.data(), &ld, pivots_.data(), x.data(), &ld, &info, 1);
  if (info < 0) throw std::runtime_error("dgetrs: argument " + std::to_string(-info));
  return x;
}

Eigen::VectorXd DenseLu::solve(const Eigen::Ref<const Eigen::VectorXd>& b) const {
  check_rows(b.rows());
  Eigen::VectorXd x = b;
  const int n = static_cast<int>(n_), nrhs = 1, ld = std::max(1, n);
  int info = 0;
  dgetrs_("N", &n, &nrhs, lu_.data(), &ld, pivots_.data(), x.data(), &ld, &info, 1);
  if (info < 0) throw std::runtime_error("dgetrs: argument " + std::to_string(-info));
  return x;
}

const char* DenseLu::backend() {
  return "LAPACK (OpenBLAS)";
}

void FloatLu::compute(Eigen::MatrixXf a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("FloatLu: matrix not square");
  n_ = a.rows();
  lu_ = std::move(a);
  pivots_.assign(static_cast<std::size_t>(n_), 0);
  const int n = static_cast<int>(n_), lda = std::max(1, n);
  int info = 0;
  sgetrf_(&n, &n, lu_.data(), &lda, pivots_.data(), &info);
  if (info < 0) throw std::runtime_error("sgetrf: argument " + std::to_string(-info));
}

Eigen::VectorXd FloatLu::solve(const Eigen::Ref<const Eigen::VectorXd>& b) const {
  if (b.rows() != n_) throw std::invalid_argument("FloatLu: right-hand side of wrong size");
  Eigen::VectorXf x = b.cast<float>();
  const int n = static_cast<int>(n_), nrhs = 1, ld = std::max(1, n);
  int info = 0;
  sgetrs_("N", &n, &nrhs, lu_.data(), &ld, pivots_.data(), x.data(), &ld, &info, 1);
  if (info < 0) throw std::runtime_error("sgetrs: argument " + std::to_string(-info));
  return x.cast<double>();
}

#else

void DenseLu::compute(Eigen::MatrixXd a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("DenseLu: matrix not square");
  n_ = a.rows();
  // In place: the factors overwrite a, no second n x n copy (the wall block is 1 GB).
  const Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd> > lu(a);
  const auto& p = lu.permutationP().indices();
  pivots_.assign(p.data(), p.data() + p.size());
  lu_ = std::move(a);
}

Eigen::MatrixXd DenseLu::solve_columns(const Eigen::MatrixXd& b) const {
  check_rows(b.rows());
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

void FloatLu::compute(Eigen::MatrixXf a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("FloatLu: matrix not square");
  n_ = a.rows();
  const Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXf> > lu(a);
  const auto& p = lu.permutationP().indices();
  pivots_.assign(p.data(), p.data() + p.size());
  lu_ = std::move(a);
}

Eigen::VectorXd FloatLu::solve(const Eigen::Ref<const Eigen::VectorXd>& b) const {
  if (b.rows() != n_) throw std::invalid_argument("FloatLu: right-hand side of wrong size");
  Eigen::VectorXf x(n_);
  for (Eigen::Index i = 0; i < n_; ++i) x[pivots_[static_cast<std::size_t>(i)]] = float(b[i]);
  lu_.triangularView<Eigen::UnitLower>().solveInPlace(x);
  lu_.triangularView<Eigen::Upper>().solveInPlace(x);
  return x.cast<double>();
}

#endif

}  // namespace capsule::common
