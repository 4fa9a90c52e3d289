#include "compare/inverse/posterior.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace capsule::compare {

namespace {

constexpr double kP1 = 0.6826894921370859, kP2 = 0.9544997361036416;
// The coarse grid finds where the mass is; the fine one, over the points within kKeep of the
// coarse minimum of chi^2 (a 2D Gaussian holds all but e^-20 of its mass inside), resolves it.
constexpr int kCoarse = 41, kFine = 81;
constexpr double kKeep = 40.0;

struct Point {
  double a, c, g, chi2, norm;
};

std::vector<Point> evaluate(const PosteriorPoint& f, const std::array<double, 4>& box, int n) {
  std::vector<Point> p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = box[0] + (box[1] - box[0]) * i / (n - 1);
      const double c = box[2] + (box[3] - box[2]) * j / (n - 1);
      if (const auto v = f(a, c)) p.push_back({a, c, (*v)[1], (*v)[0], (*v)[2]});
    }
  return p;
}

// Equal-tailed interval of a marginal on grid lines x (weights w), each line's mass spread
// evenly over its cell of width h: the cumulative is piecewise linear.
Interval lattice_interval(const std::map<double, double>& mass, double h) {
  double total = 0;
  for (const auto& [x, m] : mass) total += m;
  auto quantile = [&](double p) {
    double below = 0;
    for (const auto& [x, m] : mass) {
      if (below + m >= p * total) return x - 0.5 * h + h * (p * total - below) / m;
      below += m;
    }
    return mass.rbegin()->first + 0.5 * h;
  };
  return {quantile(0.5 - 0.5 * kP1), quantile(0.5 + 0.5 * kP1), quantile(0.5 - 0.5 * kP2),
          quantile(0.5 + 0.5 * kP2)};
}

// Equal-tailed interval of the mixture sum w_i N(g_i, s^2) / sum w_i, by bisection.
Interval mixture_interval(const std::vector<Point>& p, const std::vector<double>& w, double s) {
  double lo = INFINITY, hi = -INFINITY, total = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (w[k] > 0) lo = std::min(lo, p[k].g), hi = std::max(hi, p[k].g), total += w[k];
  lo -= 8 * s, hi += 8 * s;
  auto cdf = [&](double x) {
    double sum = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (w[k] > 0) sum += w[k] * 0.5 * std::erfc(-(x - p[k].g) / (s * M_SQRT2));
    return sum / total;
  };
  auto quantile = [&](double q) {
    double a = lo, b = hi;
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (a + b);
      (cdf(m) < q ? a : b) = m;
    }
    return 0.5 * (a + b);
  };
  return {quantile(0.5 - 0.5 * kP1), quantile(0.5 + 0.5 * kP1), quantile(0.5 - 0.5 * kP2),
          quantile(0.5 + 0.5 * kP2)};
}

}  // namespace

GridPosterior grid_posterior(const PosteriorPoint& f, const std::array<double, 4>& box,
                             double ln_gs_sigma) {
  GridPosterior r;
  const std::vector<Point> coarse = evaluate(f, box, kCoarse);
  if (coarse.empty()) return r;
  double best = INFINITY;
  for (const Point& p : coarse) best = std::min(best, p.chi2);
  // The fine box: the coarse points that hold the mass, and one coarse step around them.
  const double ha = (box[1] - box[0]) / (kCoarse - 1), hc = (box[3] - box[2]) / (kCoarse - 1);
  std::array<double, 4> fine{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const Point& p : coarse)
    if (p.chi2 <= best + kKeep)
      fine = {std::min(fine[0], p.a - ha), std::max(fine[1], p.a + ha), std::min(fine[2], p.c - hc),
              std::max(fine[3], p.c + hc)};
  fine = {std::max(fine[0], box[0]), std::min(fine[1], box[1]), std::max(fine[2], box[2]),
          std::min(fine[3], box[3])};
  int n = kFine;
  std::vector<Point> p = evaluate(f, fine, kFine);
  if (p.empty()) p = coarse, fine = box, n = kCoarse;
  best = INFINITY;
  for (const Point& q : p) best = std::min(best, q.chi2);
  std::vector<double> w(p.size());
  std::map<double, double> ma, mc;
  for (std::size_t k = 0; k < p.size(); ++k) {
    w[k] = std::exp(-0.5 * (p[k].chi2 - best));
    ma[p[k].a] += w[k], mc[p[k].c] += w[k];
  }
  const double fa = (fine[1] - fine[0]) / (n - 1), fc = (fine[3] - fine[2]) / (n - 1);
  // The prior is flat over the charted domain: the part of the box where the model answers,
  // measured by the coarse grid.
  const double domain =
      (box[1] - box[0]) * (box[3] - box[2]) * double(coarse.size()) / double(kCoarse * kCoarse);
  double best_d = INFINITY, mass_d = 0;
  for (const Point& q : p) best_d = std::min(best_d, q.chi2 + q.norm);
  for (const Point& q : p) mass_d += std::exp(-0.5 * (q.chi2 + q.norm - best_d));
  r.log_evidence = -0.5 * best_d + std::log(mass_d * fa * fc / domain);
  r.a = lattice_interval(ma, fa);
  r.ln_ca = lattice_interval(mc, fc);
  // ln G_s varies across a cell about as ln Ca does (G_s = mu V / Ca): the cell's own spread,
  // fc / sqrt(12), joins the measured one, so that a fine posterior is not read as steps.
  r.ln_gs = mixture_interval(p, w, std::hypot(ln_gs_sigma, fc / std::sqrt(12.0)));
  r.points = int(coarse.size() + p.size());
  for (const Point& q : p) r.fine.push_back({q.a, q.c, q.chi2 - best});
  r.valid = true;
  return r;
}

}  // namespace capsule::compare
