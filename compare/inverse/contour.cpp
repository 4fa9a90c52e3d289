#include "compare/inverse/contour.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "compare/cases/results.hpp"
#include "compare/sweep/database.hpp"

namespace capsule::compare {

Contour read_contour(const std::filesystem::path& file, double half_width_um) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + " cannot be read");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split_csv_line(line);
  const auto column = [&](const char* name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end())
      throw std::runtime_error(file.string() + " has no column '" + name +
                               "' (its header line names the columns z and y)");
    return std::size_t(it - head.begin());
  };
  const std::size_t iz = column("z"), iy = column("y");
  const double unit = half_width_um > 0 ? 1.0 / half_width_um : 1.0;
  Contour c;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() <= std::max(iz, iy))
      throw std::runtime_error(file.string() + " line " + std::to_string(row) +
                               " has fewer fields than its header");
    char* end = nullptr;
    const double z = std::strtod(f[iz].c_str(), &end);
    const bool z_ok = end != f[iz].c_str();
    const double y = std::strtod(f[iy].c_str(), &end);
    if (!z_ok || end == f[iy].c_str() || !std::isfinite(z) || !std::isfinite(y))
      throw std::runtime_error(file.string() + " line " + std::to_string(row) +
                               " has a value that is not a finite number");
    c.z.push_back(z * unit), c.y.push_back(y * unit);
  }
  if (c.size() < kMinContourPoints)
    throw std::runtime_error(file.string() + " has " + std::to_string(c.size()) +
                             " points, fewer than " + std::to_string(kMinContourPoints));
  return c;
}

ProfileCurve profile_curve(const std::vector<double>& samples, int refine) {
  const int k = kProfileSamples;
  std::vector<double> theta(k), y(samples.begin(), samples.begin() + k),
      z(samples.begin() + k, samples.begin() + 2 * k);
  for (int i = 0; i < k; ++i) theta[i] = double(i) / (k - 1);
  const auto fy = interp1_curve(theta, y), fz = interp1_curve(theta, z);
  ProfileCurve c;
  const int n = refine * (k - 1);
  for (int j = 0; j <= n; ++j) {
    const double t = std::min(1.0, double(j) / n);
    c.y.push_back(fy(t).value_or(NAN)), c.z.push_back(fz(t).value_or(NAN));
  }
  return c;
}

namespace {

// The closest point of the polyline to (py, pz): distance, the unit vector from it to the
// point (zero at distance zero), and its segment.
struct Nearest {
  double d, ny, nz;
  std::size_t segment;
};

// Over segments [lo, hi) only.
Nearest nearest_in(const ProfileCurve& c, double py, double pz, std::size_t lo, std::size_t hi) {
  double best = INFINITY, by = 0, bz = 0;
  std::size_t at = lo;
  for (std::size_t s = lo; s < hi; ++s) {
    const double ey = c.y[s + 1] - c.y[s], ez = c.z[s + 1] - c.z[s];
    const double len2 = ey * ey + ez * ez;
    const double t =
        len2 > 0 ? std::clamp(((py - c.y[s]) * ey + (pz - c.z[s]) * ez) / len2, 0.0, 1.0) : 0.0;
    const double qy = c.y[s] + t * ey, qz = c.z[s] + t * ez;
    const double d2 = (py - qy) * (py - qy) + (pz - qz) * (pz - qz);
    if (d2 < best) best = d2, by = qy, bz = qz, at = s;
  }
  const double d = std::sqrt(best);
  return d > 0 ? Nearest{d, (py - by) / d, (pz - bz) / d, at} : Nearest{0.0, 0.0, 0.0, at};
}

// Near segment `hint` (the last fit's, the shift having moved little since; without one, the
// closest vertex's), widening the window while the closest point sits on its edge.
Nearest nearest(const ProfileCurve& c, double py, double pz, std::size_t hint) {
  const std::size_t segments = c.y.size() - 1;
  if (hint >= segments) {
    double best = INFINITY;
    for (std::size_t v = 0; v <= segments; ++v) {
      const double d2 = (py - c.y[v]) * (py - c.y[v]) + (pz - c.z[v]) * (pz - c.z[v]);
      if (d2 < best) best = d2, hint = std::min(v, segments - 1);
    }
  }
  for (std::size_t w = 4;; w *= 2) {
    const std::size_t lo = hint > w ? hint - w : 0, hi = std::min(segments, hint + w + 1);
    const Nearest q = nearest_in(c, py, pz, lo, hi);
    const bool inside = (q.segment > lo || lo == 0) && (q.segment + 1 < hi || hi == segments);
    if (inside) return q;
  }
}

}  // namespace

std::vector<double> contour_residuals(const ProfileCurve& curve, const Contour& c,
                                      const std::vector<double>& sample_error, double* shift,
                                      double* norm) {
  const auto [cz0, cz1] = std::minmax_element(c.z.begin(), c.z.end());
  const auto [mz0, mz1] = std::minmax_element(curve.z.begin(), curve.z.end());
  // From the centres of the two axial extents, Gauss-Newton on the distances:
  // d(d_j)/d(z0) = -n_z (the point moves by -dz0 along the axis).
  double z0 = 0.5 * (*cz0 + *cz1) - 0.5 * (*mz0 + *mz1);
  std::vector<std::size_t> hint(c.size(), std::size_t(-1));
  std::vector<double> r(c.size());
  for (int it = 0; it < 12; ++it) {
    double num = 0, den = 0;
    for (std::size_t j = 0; j < c.size(); ++j) {
      const Nearest q = nearest(curve, std::abs(c.y[j]), c.z[j] - z0, hint[j]);
      hint[j] = q.segment;
      num += q.d * q.nz, den += q.nz * q.nz;
    }
    if (!(den > 0)) break;
    const double step = num / den;
    z0 += step;
    // 1e-7 ell: far below any edge an image gives (a pixel is about 0.02 ell).
    if (std::abs(step) < 1e-7) break;
  }
  const double c2 = c.error * c.error + 1e-12;
  const double per_sample =
      sample_error.size() > 1 ? double(sample_error.size() - 1) / double(curve.y.size() - 1) : 0.0;
  double sum = 0;
  for (std::size_t j = 0; j < c.size(); ++j) {
    const Nearest q = nearest(curve, std::abs(c.y[j]), c.z[j] - z0, hint[j]);
    double e2 = 0;
    if (sample_error.size() == 1) e2 = sample_error[0] * sample_error[0];
    if (sample_error.size() > 1) {
      // The segment's middle, in profile samples.
      const double u = (double(q.segment) + 0.5) * per_sample;
      const std::size_t i = std::min(std::size_t(u), sample_error.size() - 2);
      const double e = sample_error[i] + (u - double(i)) * (sample_error[i + 1] - sample_error[i]);
      e2 = e * e;
    }
    r[j] = q.d / std::sqrt(c2 + e2);
    sum += std::log1p(e2 / c2);
  }
  if (shift) *shift = z0;
  if (norm) *norm = sum;
  return r;
}

Contour sample_contour(const ProfileCurve& curve, int n, double z0) {
  std::vector<double> s(curve.y.size(), 0.0);
  for (std::size_t i = 1; i < s.size(); ++i)
    s[i] = s[i - 1] + std::hypot(curve.y[i] - curve.y[i - 1], curve.z[i] - curve.z[i - 1]);
  Contour c;
  std::size_t i = 0;
  for (int j = 0; j < n; ++j) {
    const double at = s.back() * j / std::max(1, n - 1);
    while (i + 2 < s.size() && s[i + 1] < at) ++i;
    const double t = s[i + 1] > s[i] ? std::clamp((at - s[i]) / (s[i + 1] - s[i]), 0.0, 1.0) : 0.0;
    c.y.push_back(curve.y[i] + t * (curve.y[i + 1] - curve.y[i]));
    c.z.push_back(curve.z[i] + t * (curve.z[i + 1] - curve.z[i]) + z0);
  }
  return c;
}

}  // namespace capsule::compare
