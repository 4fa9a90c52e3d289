#pragma once
// What one run of either model produces; written by write_run (run_output.cpp) into the
// files of DESIGN section 9.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "common/io.hpp"
#include "common/outcome.hpp"
#include "common/profile.hpp"
#include "common/scene.hpp"

namespace capsule::common {

struct History {
  std::vector<double> t, area, volume, length, axial_length, velocity, pressure_drop;
  /// Column names in history.csv, result.h5 and checkpoint.h5, in the order of columns().
  static constexpr std::array<const char*, 7> names = {
      "t", "area", "volume", "length", "axial_length", "velocity", "extra_pressure_drop"};
  std::array<std::vector<double>*, 7> columns() {
    return {&t, &area, &volume, &length, &axial_length, &velocity, &pressure_drop};
  }
  std::array<const std::vector<double>*, 7> columns() const {
    return {&t, &area, &volume, &length, &axial_length, &velocity, &pressure_drop};
  }
  void clear() { *this = History{}; }
};

struct RunResult {
  Scene scene;
  ModelKind model = ModelKind::Axisym;  // the model that ran (never Auto)
  std::string model_reason;
  Outcome outcome = Outcome::TimeLimit;
  double time = 0;
  long steps = 0;
  long rhs_evaluations = 0;
  double wall_seconds = 0;
  int threads = 1;
  double velocity = 0, pressure_drop = 0, area = 1, volume = 1;
  Profile profile;
  ProfileMetrics metrics;
  int capsule_nodes = 0, capsule_elements = 0, wall_nodes = 0;
  History history;
  std::vector<H5Dataset> shape;  // final shape and tensions, model-specific datasets
  std::string note;              // e.g. how tau2 was smoothed for compression zones
  /// Scene-specific metrics added to summary.json (e.g. taylor_deformation in shear).
  std::vector<std::pair<std::string, double>> extra_metrics;
  /// 3D: the z = 0 cross-section (x, y), written as cross_section.csv.
  std::vector<std::array<double, 2>> cross_section;
  /// The model's final state vector (model-specific; axisym: the start of a continuation).
  std::vector<double> state;
  /// Further text files of the run folder (e.g. result.xmf), name -> content.
  std::vector<std::pair<std::string, std::string>> extra_files;
};

/// summary.json (DESIGN section 9), profile.csv and result.h5 in dir (created if needed).
void write_run(const RunResult& r, const std::filesystem::path& dir);
/// The summary.json text of a run (also embedded by camax and compare).
std::string summary_json(const RunResult& r);

}  // namespace capsule::common
