#pragma once
// A database.csv of `capsule sweep` read back as series along Ca, one per a/ell, and the
// interpolant both `capsule infer` and the database figures use (issue 12).

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace capsule::compare {

/// The charted rows of one a/ell, sorted by Ca: steady shapes and those whose metrics stood
/// still in mesh-scale folds (column `stationary`; a file without it charts `steady`).
struct DatabaseSeries {
  double a = 0;
  std::vector<double> ca;
  std::map<std::string, std::vector<double>> value;  // column name -> one value per Ca
};

/// A database: the scene shared by its rows (from its first charted row) and its series.
struct Database {
  std::string pore, model, membrane;
  int mesh_level = 0;
  std::vector<DatabaseSeries> series;
};

/// The series of `file` over `columns` (rows with a missing value in one of them are left
/// out); throws std::runtime_error with a one-line reason when the file cannot be read or
/// lacks a column.
Database read_database(const std::filesystem::path& file, const std::vector<std::string>& columns);

/// Columns of a database interpolated in (a/ell, Ca): monotone cubics in Ca along each a/ell
/// with two charted Ca or more, then across a/ell at that Ca (interp1); and each grid point's
/// leave-one-out error, the larger of the errors without the point and without its a/ell.
class GridTable {
 public:
  /// Throws std::runtime_error when fewer than two a/ell have two charted Ca each.
  GridTable(const Database& db, const std::vector<std::string>& columns);
  /// The columns at (a, Ca), nullopt outside the charted domain.
  std::optional<std::vector<double>> at(double a, double ca) const;
  /// A quarter of the leave-one-out errors of the grid points around (a, Ca), the largest of
  /// each column: measured at twice the grid spacing, and the interpolant's error falls as the
  /// spacing squared.
  std::vector<double> error_near(double a, double ca) const;
  /// The same quarter of the leave-one-out errors, but continuous in (a, Ca): linear in ln Ca
  /// between a row's grid points (its end values beyond them), then linear in a/ell between
  /// the two rows about a. For a likelihood whose normalisation counts the error many times
  /// (a contour's points): error_near's steps across grid lines would move its maximum.
  std::vector<double> error_smooth(double a, double ca) const;
  /// The largest leave-one-out error of each column over the grid.
  const std::vector<double>& largest_error() const { return largest_; }
  /// a/ell and Ca ranges: {a_lo, a_hi, ca_lo, ca_hi}.
  std::array<double, 4> domain() const;
  std::size_t columns() const { return largest_.size(); }
  /// The grid points (a/ell, Ca) of the series, where the interpolant is the data.
  std::vector<std::array<double, 2>> nodes() const;

 private:
  struct Series {
    double a;
    std::vector<double> ca;
    std::vector<std::vector<double>> v;    // [column][Ca]
    std::vector<std::vector<double>> loo;  // [Ca][column]
  };
  using Curve = std::function<std::optional<double>(double)>;
  static std::optional<std::vector<double>> interpolate(
      const std::vector<Series>& series, const std::vector<std::vector<Curve>>* curves, double a,
      double ca);
  std::vector<Series> series_;
  std::vector<std::vector<Curve>> curves_;  // [series][column], built once
  std::vector<double> largest_;
};

/// The fields of one CSV line (no quoting: the project's CSV files have none).
std::vector<std::string> split_csv_line(const std::string& line);

/// y(x) through the points (x increasing) by monotone cubics (PCHIP: no overshoot between
/// grid points, so a monotone metric stays monotone and an inversion has one answer);
/// linear below 4 points; nullopt outside [x.front(), x.back()].
std::optional<double> interp1(std::vector<double> x, std::vector<double> y, double at);
/// The same interpolant built once, for many evaluations (interp1 builds it at every call).
std::function<std::optional<double>(double)> interp1_curve(std::vector<double> x,
                                                           std::vector<double> y);

}  // namespace capsule::compare
