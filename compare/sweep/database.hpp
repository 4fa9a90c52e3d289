#pragma once
// A database.csv of `capsule sweep` read back as series along Ca, one per a/ell, and the
// interpolant both `capsule infer` and the database figures use (issue 12).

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
