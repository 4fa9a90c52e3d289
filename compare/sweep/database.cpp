#include "compare/sweep/database.hpp"

#include <algorithm>
#include <cmath>
// Boost 1.74's pchip.hpp calls isnan unqualified: std::isnan must be visible at global scope.
using std::isnan;
#include <boost/math/interpolators/pchip.hpp>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "common/physics/scene.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream l(line);
  for (std::string item; std::getline(l, item, ',');) f.push_back(item);
  return f;
}

namespace {

// The scene columns every charted row must share: a database interpolates one scene in
// (a/ell, Ca), and rows of another pore, model, membrane, law or mesh level would be mixed in.
const char* const kSceneColumns[] = {"pore", "model", "membrane", "law", "skalak_c", "mesh_level"};

// Metrics that are positive by their nature (a length, a speed, a size).
bool positive_metric(const std::string& c) {
  return c == "length" || c == "axial_length" || c == "apparent_size_ratio" || c == "velocity";
}

}  // namespace

namespace {

using Columns = std::map<std::string, std::size_t>;

// One data line of a database.csv, its cells by column name; `at` ("FILE line N: ") opens
// every refusal.
struct Row {
  const Columns& col;
  std::vector<std::string> f;
  std::string at;
  int number;

  std::string cell(const std::string& c) const {
    const std::size_t k = col.at(c);
    return k < f.size() ? f[k] : std::string();
  }
  double num(const std::string& c) const {
    const std::string text = cell(c);
    if (text.empty()) return double(NAN);
    const std::optional<double> v = common::parse_double(text);
    if (!v) throw std::runtime_error(at + "column " + c + ": \"" + text + "\" is not a number");
    return *v;
  }
};

// A charted row must give finite values, a positive (a/ell, Ca), positive lengths and speeds.
void check_charted(const Row& r, const std::vector<std::string>& needed,
                   const std::vector<std::string>& columns) {
  for (const std::string& c : needed)
    if (!std::isfinite(r.num(c)))
      throw std::runtime_error(r.at + "column " + c + ": " +
                               (r.cell(c).empty() ? "empty" : r.cell(c)) +
                               " in a charted row (allowed: a finite number)");
  if (r.num("size_ratio") <= 0.0 || r.num("ca") <= 0.0)
    throw std::runtime_error(r.at + "a/ell " + r.cell("size_ratio") + ", Ca " + r.cell("ca") +
                             " (allowed: both > 0)");
  for (const std::string& c : columns)
    if (positive_metric(c) && r.num(c) <= 0.0)
      throw std::runtime_error(r.at + "column " + c + ": " + r.cell(c) + " (allowed: > 0)");
}

// The scene columns of a charted row against those of the first one (column -> value, line).
void check_scene(const Row& r, std::map<std::string, std::pair<std::string, int>>& scene) {
  for (const char* c : kSceneColumns) {
    if (!r.col.count(c)) continue;
    const auto [it, fresh] = scene.emplace(c, std::pair{r.cell(c), r.number});
    if (!fresh && it->second.first != r.cell(c))
      throw std::runtime_error(r.at + std::string(c) + " " + r.cell(c) + ", where line " +
                               std::to_string(it->second.second) + " has " + it->second.first +
                               " (a database holds one scene)");
  }
}

// database.csv is sorted by Ca within a/ell (sweep.cpp); sorted anyway for other files.
DatabaseSeries sorted_by_ca(const DatabaseSeries& s, const std::vector<std::string>& columns) {
  std::vector<std::size_t> order(s.ca.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto i, auto j) { return s.ca[i] < s.ca[j]; });
  DatabaseSeries sorted{s.a, {}, {}};
  for (std::size_t i : order) {
    sorted.ca.push_back(s.ca[i]);
    for (const std::string& c : columns) sorted.value[c].push_back(s.value.at(c)[i]);
  }
  return sorted;
}

}  // namespace

Database read_database(const fs::path& file, const std::vector<std::string>& columns) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw std::runtime_error(file.string() + " is a folder, not a database.csv");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + " cannot be read");
  std::string line;
  std::getline(in, line);
  Columns col;
  const std::vector<std::string> names = split_csv_line(line);
  for (std::size_t k = 0; k < names.size(); ++k) col[names[k]] = k;
  const std::string charted = col.count("stationary") ? "stationary" : "steady";
  std::vector<std::string> needed = {"size_ratio", "ca", charted};
  needed.insert(needed.end(), columns.begin(), columns.end());
  for (const std::string& c : needed)
    if (!col.count(c))
      throw std::runtime_error(file.string() + " has no column " + c +
                               " (a database.csv of capsule sweep)");
  Database db;
  std::map<double, DatabaseSeries> by_a;
  std::map<std::pair<double, double>, int> seen;             // (a/ell, Ca) -> line
  std::map<std::string, std::pair<std::string, int>> scene;  // column -> (value, line)
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const Row r{col, split_csv_line(line), file.string() + " line " + std::to_string(number) + ": ",
                number};
    // getline drops a trailing empty field: "a,b," has two fields and means three.
    const std::size_t fields = r.f.size() + (line.back() == ',' ? 1 : 0);
    if (fields != names.size())
      throw std::runtime_error(r.at + std::to_string(fields) + " fields where the header has " +
                               std::to_string(names.size()) + " (a truncated row?)");
    // Every row, charted or not, is one case of the grid.
    const double a = r.num("size_ratio"), ca = r.num("ca");
    if (const auto [it, fresh] = seen.emplace(std::pair{a, ca}, number); !fresh)
      throw std::runtime_error(r.at + "a/ell " + r.cell("size_ratio") + ", Ca " + r.cell("ca") +
                               " again (first at line " + std::to_string(it->second) + ")");
    if (r.num(charted) != 1.0) continue;
    check_charted(r, needed, columns);
    check_scene(r, scene);
    if (by_a.empty()) {
      for (auto [name, field] : {std::pair{"pore", &db.pore}, std::pair{"model", &db.model},
                                 std::pair{"membrane", &db.membrane}})
        if (col.count(name)) *field = r.cell(name);
      if (col.count("mesh_level")) db.mesh_level = int(r.num("mesh_level"));
    }
    DatabaseSeries& s = by_a[a];
    s.a = a;
    s.ca.push_back(ca);
    for (const std::string& c : columns) s.value[c].push_back(r.num(c));
  }
  for (const auto& [a, s] : by_a) db.series.push_back(sorted_by_ca(s, columns));
  return db;
}

std::optional<double> interp1(std::vector<double> x, std::vector<double> y, double at) {
  if (x.size() < 2 || at < x.front() || at > x.back()) return std::nullopt;
  if (x.size() < 4) {
    const std::size_t i = std::min<std::size_t>(
        x.size() - 2, std::upper_bound(x.begin(), x.end(), at) - x.begin() - 1);
    const double t = (at - x[i]) / (x[i + 1] - x[i]);
    return y[i] + t * (y[i + 1] - y[i]);
  }
  return boost::math::interpolators::pchip<std::vector<double>>(std::move(x), std::move(y))(at);
}

std::function<std::optional<double>(double)> interp1_curve(std::vector<double> x,
                                                           std::vector<double> y) {
  if (x.size() < 4)
    return [x = std::move(x), y = std::move(y)](double at) { return interp1(x, y, at); };
  const double lo = x.front(), hi = x.back();
  const boost::math::interpolators::pchip<std::vector<double>> p(std::move(x), std::move(y));
  return [p, lo, hi](double at) -> std::optional<double> {
    if (at < lo || at > hi) return std::nullopt;
    return p(at);
  };
}

GridTable::GridTable(const Database& db, const std::vector<std::string>& columns)
    : largest_(columns.size(), 0.0) {
  for (const DatabaseSeries& d : db.series) {
    if (d.ca.size() < 2) continue;
    Series s{d.a, d.ca, {}, {}};
    for (const std::string& c : columns) s.v.push_back(d.value.at(c));
    series_.push_back(std::move(s));
  }
  if (series_.size() < 2)
    throw std::runtime_error("fewer than two a/ell with two steady cases each");
  const std::size_t n = columns.size();
  for (std::size_t r = 0; r < series_.size(); ++r) {
    Series& row = series_[r];
    row.loo.assign(row.ca.size(), std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < row.ca.size(); ++i) {
      std::vector<Series> without_point = series_, without_row = series_;
      Series& w = without_point[r];
      w.ca.erase(w.ca.begin() + long(i));
      for (auto& v : w.v) v.erase(v.begin() + long(i));
      without_row.erase(without_row.begin() + long(r));
      for (const auto* rows : {&without_point, &without_row}) {
        const auto p = interpolate(*rows, nullptr, row.a, row.ca[i]);
        if (!p) continue;
        for (std::size_t k = 0; k < n; ++k)
          row.loo[i][k] = std::max(row.loo[i][k], std::abs((*p)[k] - row.v[k][i]));
      }
      for (std::size_t k = 0; k < n; ++k) largest_[k] = std::max(largest_[k], row.loo[i][k]);
    }
  }
  for (const Series& s : series_) {
    std::vector<Curve> c;
    for (std::size_t k = 0; k < n; ++k) c.push_back(interp1_curve(s.ca, s.v[k]));
    curves_.push_back(std::move(c));
  }
}

std::optional<std::vector<double>> GridTable::interpolate(
    const std::vector<Series>& series, const std::vector<std::vector<Curve>>* curves, double a,
    double ca) {
  const std::size_t n = series.front().v.size();
  std::vector<double> out(n);
  std::vector<double> as, vs;
  for (std::size_t k = 0; k < n; ++k) {
    as.clear(), vs.clear();
    for (std::size_t i = 0; i < series.size(); ++i)
      if (const auto v = curves ? (*curves)[i][k](ca) : interp1(series[i].ca, series[i].v[k], ca))
        as.push_back(series[i].a), vs.push_back(*v);
    const std::optional<double> v = interp1(as, vs, a);
    if (!v) return std::nullopt;
    out[k] = *v;
  }
  return out;
}

std::optional<std::vector<double>> GridTable::at(double a, double ca) const {
  return interpolate(series_, &curves_, a, ca);
}

std::vector<double> GridTable::error_near(double a, double ca) const {
  std::vector<double> e(largest_.size(), 0.0);
  auto lo = std::lower_bound(series_.begin(), series_.end(), a,
                             [](const Series& r, double v) { return r.a < v; });
  const std::size_t r1 = std::min<std::size_t>(lo - series_.begin(), series_.size() - 1);
  const std::size_t r0 = r1 > 0 ? r1 - 1 : 0;
  for (std::size_t r : {r0, r1}) {
    const Series& row = series_[r];
    const std::size_t i1 = std::min<std::size_t>(
        std::lower_bound(row.ca.begin(), row.ca.end(), ca) - row.ca.begin(), row.ca.size() - 1);
    for (std::size_t i : {i1 > 0 ? i1 - 1 : 0, i1})
      for (std::size_t k = 0; k < e.size(); ++k) e[k] = std::max(e[k], 0.25 * row.loo[i][k]);
  }
  return e;
}

std::vector<double> GridTable::error_smooth(double a, double ca) const {
  // One row's error at ca, linear in ln Ca, held at the row's ends.
  const auto along = [&](const Series& row, std::size_t k) {
    const auto hi = std::lower_bound(row.ca.begin(), row.ca.end(), ca);
    if (hi == row.ca.begin()) return row.loo.front()[k];
    if (hi == row.ca.end()) return row.loo.back()[k];
    const std::size_t i = std::size_t(hi - row.ca.begin());
    const double t = std::log(ca / row.ca[i - 1]) / std::log(row.ca[i] / row.ca[i - 1]);
    return row.loo[i - 1][k] + t * (row.loo[i][k] - row.loo[i - 1][k]);
  };
  auto hi = std::lower_bound(series_.begin(), series_.end(), a,
                             [](const Series& r, double v) { return r.a < v; });
  if (hi == series_.begin()) ++hi;
  if (hi == series_.end()) --hi;
  const Series &r0 = *(hi - 1), &r1 = *hi;
  const double t = std::clamp((a - r0.a) / (r1.a - r0.a), 0.0, 1.0);
  std::vector<double> e(largest_.size());
  for (std::size_t k = 0; k < e.size(); ++k)
    e[k] = 0.25 * ((1 - t) * along(r0, k) + t * along(r1, k));
  return e;
}

std::vector<std::array<double, 2>> GridTable::nodes() const {
  std::vector<std::array<double, 2>> p;
  for (const Series& r : series_)
    for (double c : r.ca) p.push_back({r.a, c});
  return p;
}

std::array<double, 4> GridTable::domain() const {
  double lo = INFINITY, hi = 0;
  for (const Series& r : series_) lo = std::min(lo, r.ca.front()), hi = std::max(hi, r.ca.back());
  return {series_.front().a, series_.back().a, lo, hi};
}

}  // namespace capsule::compare
