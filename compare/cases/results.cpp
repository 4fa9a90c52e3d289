#include "compare/cases/results.hpp"

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace capsule::compare {

namespace fs = std::filesystem;

double json_number(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return {};
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return {};
  }
}

double radius_at_z0_csv(const fs::path& profile_csv) {
  const auto c = read_csv_columns(profile_csv, 3);
  common::Profile p;
  p.theta_over_pi = c[0], p.y = c[1], p.z = c[2];
  return radius_at_z0(p);
}

common::Profile read_profile_csv(const fs::path& profile_csv) {
  const auto c = read_csv_columns(profile_csv, 5);
  return {c[0], c[1], c[2], c[3], c[4], {}};
}

std::vector<double> profile_samples(const common::Profile& p) {
  const int n = p.size();
  if (n < 2 || !(p.theta_over_pi.front() <= 1e-9) || !(p.theta_over_pi.back() >= 1.0 - 1e-9))
    return {};
  std::vector<double> out(2 * kProfileSamples);
  int i = 0;
  for (int k = 0; k < kProfileSamples; ++k) {
    const double t = double(k) / (kProfileSamples - 1);
    while (i + 2 < n && p.theta_over_pi[i + 1] < t) ++i;
    const double t0 = p.theta_over_pi[i], t1 = p.theta_over_pi[i + 1];
    const double s = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
    out[k] = p.y[i] + s * (p.y[i + 1] - p.y[i]);
    out[kProfileSamples + k] = p.z[i] + s * (p.z[i + 1] - p.z[i]);
  }
  return out;
}

std::vector<std::vector<double>> read_csv_columns(const fs::path& file, std::size_t n) {
  std::vector<std::vector<double>> cols(n);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string item; std::getline(ss, item, ',');)
      v.push_back(std::strtod(item.c_str(), nullptr));
    if (v.size() < n) continue;
    for (std::size_t k = 0; k < n; ++k) cols[k].push_back(v[k]);
  }
  return cols;
}

double radius_at_z0(const common::Profile& p) {
  // The side of the profile crosses z = 0 (z from the centre of mass) once: the front is
  // at z > 0 and the rear, dimpled or not, at z < 0.
  for (int i = 0; i + 1 < p.size(); ++i)
    if ((p.z[i] >= 0.0) != (p.z[i + 1] >= 0.0)) {
      const double s = p.z[i] / (p.z[i] - p.z[i + 1]);
      return p.y[i] + s * (p.y[i + 1] - p.y[i]);
    }
  return NAN;
}

}  // namespace capsule::compare
