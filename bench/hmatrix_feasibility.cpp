// Can the 3D model's dense operators become hierarchical matrices? (issue 10: level 4 within
// 16 GiB.) A feasibility table, not part of the model: the free-space single layer of the
// capsule mesh (eq. 2.10's Stokeslet, 3 x 3 per node pair) compressed with hmat-oss (Debian's
// libhmat-oss-dev, Airbus, GPL-2+: built only when found, and linked by this program alone).
//
// The operator is a collocation surrogate of the model's P2 single layer: node-to-node
// Stokeslets S(x_p - x_q) w with the uniform weight w = 4 pi a^2 / N, and on the diagonal the
// integral of the Stokeslet over the flat disc of area w at the node (2 pi rho I + pi rho
// (I - n n), rho = sqrt(w / pi)). Its far field, which decides the ranks, is the model's;
// the near field (quadrature of the singular element integrals) stays dense in either case.
//
// Printed per level: dense bytes, compressed bytes, assembly time, relative error of a product
// against the direct O(N^2) sum, H-LU time and bytes, and the relative residual of a solve.

#include <hmat/hmat.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "threed/mesh.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using Eigen::VectorXd;
constexpr double kPi = std::numbers::pi;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Surrogate {
  capsule::threed::Points x;
  double w = 0, rho = 0;
  // Entry (i, j) with i = 3 p + a, j = 3 q + b.
  double entry(int i, int j) const {
    const int p = i / 3, a = i % 3, q = j / 3, b = j % 3;
    if (p == q) {
      const Eigen::RowVector3d n = x.row(p).normalized();
      return 2.0 * kPi * rho * (a == b) + kPi * rho * ((a == b) - n[a] * n[b]);
    }
    const Eigen::RowVector3d r = x.row(p) - x.row(q);
    const double d = r.norm();
    return w * ((a == b) / d + r[a] * r[b] / (d * d * d));
  }
};

void interaction(void* data, int i, int j, void* result) {
  *static_cast<double*>(result) = static_cast<const Surrogate*>(data)->entry(i, j);
}

// y = A v by the direct sum (the reference of the product's error).
VectorXd direct_product(const Surrogate& s, const VectorXd& v) {
  const int n = static_cast<int>(v.size());
  VectorXd y = VectorXd::Zero(n);
#pragma omp parallel for schedule(dynamic, 16)
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int j = 0; j < n; ++j) sum += s.entry(i, j) * v[j];
    y[i] = sum;
  }
  return y;
}

std::string bytes(double b) {
  char out[32];
  std::snprintf(out, sizeof out, b >= 1e9 ? "%.2f GB" : "%.0f MB", b >= 1e9 ? b / 1e9 : b / 1e6);
  return out;
}

void row(int level, double eps, hmat_interface_t& hmat) {
  Surrogate s;
  s.x = capsule::threed::icosphere(level, 1.0).x;
  const int nodes = static_cast<int>(s.x.rows()), n = 3 * nodes;
  s.w = 4.0 * kPi / nodes;
  s.rho = std::sqrt(s.w / kPi);
  std::vector<double> coords(3 * n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) coords[3 * i + c] = s.x(i / 3, c);

  hmat_clustering_algorithm_t* clustering = hmat_create_clustering_median();
  hmat_cluster_tree_t* tree = hmat_create_cluster_tree(coords.data(), 3, n, clustering);
  hmat_delete_clustering(clustering);
  hmat_admissibility_t* adm = hmat_create_admissibility_standard(2.0);
  hmat_matrix_t* a = hmat.create_empty_hmatrix_admissibility(tree, tree, 0, adm);
  hmat_delete_admissibility(adm);
  hmat.set_low_rank_epsilon(a, eps);  // recompression (its default, 1e-4, caps the accuracy)

  auto t = Clock::now();
  hmat_assemble_context_t ctx;
  hmat_assemble_context_init(&ctx);
  ctx.user_context = &s;
  ctx.compression = hmat_create_compression_aca_plus(eps);
  ctx.simple_compute = interaction;
  ctx.progress = nullptr;
  hmat.assemble_generic(a, &ctx);
  hmat_delete_compression(ctx.compression);
  const double assembly = since(t);
  hmat_info_t info;
  hmat.get_info(a, &info);
  const double compressed = 8.0 * info.compressed_size, dense = 8.0 * info.uncompressed_size;

  std::mt19937 gen(7);
  std::normal_distribution<double> normal;
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(gen);
  VectorXd hv = VectorXd::Zero(n);
  double one = 1.0, zero = 0.0;
  t = Clock::now();
  hmat.gemv('N', &one, a, v.data(), &zero, hv.data(), 1);
  const double product = since(t);
  const VectorXd ref = direct_product(s, v);
  const double product_error = (hv - ref).norm() / ref.norm();

  t = Clock::now();
  hmat_factorization_context_t fctx;
  hmat_factorization_context_init(&fctx);
  fctx.factorization = hmat_factorization_lu;
  fctx.progress = nullptr;
  hmat.factorize_generic(a, &fctx);
  const double lu = since(t);
  hmat.get_info(a, &info);
  const double lu_bytes = 8.0 * info.compressed_size;
  VectorXd x = ref;  // solve A x = A v: x should be v
  hmat.solve_systems(a, x.data(), 1);
  const double solve_error = (x - v).norm() / v.norm();

  std::printf("  %5d %7d %9.0e %10s %10s %8.1f %10.2e %8.3f %8.1f %10s %10.2e\n", level, n, eps,
              bytes(dense).c_str(), bytes(compressed).c_str(), assembly, product_error, product, lu,
              bytes(lu_bytes).c_str(), solve_error);
  std::fflush(stdout);
  hmat.destroy(a);
  hmat_delete_cluster_tree(tree);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> levels = {2, 3, 4};
  std::vector<double> tolerances = {1e-4, 1e-6};
  if (argc > 1) levels = {std::atoi(argv[1])};
  if (argc > 2) tolerances = {std::atof(argv[2])};
  hmat_interface_t hmat;
  hmat_settings_t settings;
  hmat_get_parameters(&settings);
  hmat_init_default_interface(&hmat, HMAT_DOUBLE_PRECISION);
  hmat_set_parameters(&settings);
  if (hmat.init() != 0) return std::fprintf(stderr, "hmat-oss did not initialise\n"), 1;
  std::printf(
      "free-space single layer of the capsule mesh (collocation surrogate), hmat-oss ACA+, eta 2\n"
      "  level    dofs   epsilon      dense compressed  build_s  product_err   prod_s     lu_s"
      "   lu_bytes  solve_err\n");
  for (int level : levels)
    for (double eps : tolerances) row(level, eps, hmat);
  hmat.finalize();
  return 0;
}
