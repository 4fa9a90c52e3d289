#pragma once
// Agreement metrics of a paired run and the gnuplot figures of the reference paper's
// style (fig5a: yz profiles, fig5b: z = 0 cross-profiles, fig6: tensions along theta).

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/run_result.hpp"

namespace capsule::compare {

/// A NaN of type double for nlohmann::json::value(key, default): the default's type is the
/// result's, and NAN is a float (a Ca of 0.1125 read back that way is 0.11250000447).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Axisymmetric-vs-3D agreement on one scene (comparison.json).
struct Agreement {
  double profile_distance = 0;         // max distance of a 3D yz point to the axisym profile
  double cross_section_deviation = 0;  // RMS of the 3D z = 0 radius about the axisym radius
  double axisym_radius_z0 = 0;         // the axisymmetric radius at z = 0
  double tau1_max_difference = 0;      // relative, 3D over axisym minus 1
  double length_difference = 0, velocity_difference = 0;  // relative
  /// profile_distance over the 3D points outside the axisymmetric compression zone.
  double taut_profile_distance = 0;
  /// z of the rear and front poles (theta = pi, 0), 3D minus axisym, z from the centroid.
  double rear_pole_difference = 0, front_pole_difference = 0;
  double pressure_drop_difference = 0;  // relative, eq. (2.14)
};
Agreement agreement(const common::RunResult& axisym, const common::RunResult& threed);

/// Radius of a profile where it crosses z = 0 (z from the centre of mass); NaN if none.
double radius_at_z0(const common::Profile& p);

/// The same from a profile.csv file (theta_over_pi, y, z, ...).
double radius_at_z0_csv(const std::filesystem::path& profile_csv);
/// The first five columns of a run's profile.csv (theta/pi, y, z, tau1, tau2) as a Profile.
common::Profile read_profile_csv(const std::filesystem::path& profile_csv);

/// The first n columns of a CSV file with a header line; rows with fewer are skipped.
std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& file, std::size_t n);

/// j[key] as a number; NaN when j is not an object, has no such key, or holds null there
/// (summary.json writes non-finite numbers as null).
double json_number(const nlohmann::json& j, const char* key);

/// The JSON of a file (summary.json, comparison.json); null when missing or unreadable.
nlohmann::json read_json(const std::filesystem::path& p);

/// What keeps dir from being drawn, as "<file>: <problem>" (file relative to dir, e.g.
/// "axisym/profile.csv: line 4 has 3 cells, expected 5"), or empty when every input the
/// figures read is there and well-formed: comparison.json (an object) with the run folders
/// axisym/ and threed/, or a run folder's summary.json; in each run folder summary.json
/// (model, scene, pore, size_ratio, ca, mesh_level, metrics.compression_{z,theta}),
/// profile.csv and, when present, cross_section.csv (header, at least two finite rows).
std::string figure_input_problem(const std::filesystem::path& dir);

/// Writes figures.gp into dir and runs gnuplot there: fig5a, fig5b (when a 3D run has a
/// cross-section) and fig6, PNG and PDF. dir is a comparison folder (comparison.json,
/// axisym/, threed/) or a run folder (summary.json). Returns "figures: ..." naming what
/// was drawn, or the reason nothing was (figure_input_problem is checked first, so that a
/// bad input never reaches gnuplot or changes a file).
std::string draw_figures(const std::filesystem::path& dir);

}  // namespace capsule::compare
