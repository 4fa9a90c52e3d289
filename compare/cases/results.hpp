#pragma once
// Reading what runs wrote (summary.json, profile.csv, any CSV with a header line) for the
// layers that gather runs into tables, figures and databases.

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/physics/profile.hpp"

namespace capsule::compare {

/// A NaN of type double for nlohmann::json::value(key, default): the default's type is the
/// result's, and NAN is a float (a Ca of 0.1125 read back that way is 0.11250000447).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Radius of a profile where it crosses z = 0 (z from the centre of mass); NaN if none.
double radius_at_z0(const common::Profile& p);

/// The same from a profile.csv file (theta_over_pi, y, z, ...).
double radius_at_z0_csv(const std::filesystem::path& profile_csv);
/// The first five columns of a run's profile.csv (theta/pi, y, z, tau1, tau2) as a Profile.
common::Profile read_profile_csv(const std::filesystem::path& profile_csv);

/// The profile at kProfileSamples reference angles theta / pi = k / (kProfileSamples - 1),
/// front pole to rear pole: y at [k], z at [kProfileSamples + k], linear in theta between
/// the run's points (about five per element at 3D level 3). The reference angle is material,
/// so the samples of neighbouring runs interpolate into a profile (database.csv's profile
/// columns, contour inference). Empty when the profile does not span [0, 1].
inline constexpr int kProfileSamples = 33;
std::vector<double> profile_samples(const common::Profile& p);

/// The first n columns of a CSV file with a header line; rows with fewer are skipped.
std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& file, std::size_t n);

/// j[key] as a number; NaN when j is not an object, has no such key, or holds null there
/// (summary.json writes non-finite numbers as null).
double json_number(const nlohmann::json& j, const char* key);

/// The JSON of a file (summary.json, comparison.json); null when missing or unreadable.
nlohmann::json read_json(const std::filesystem::path& p);

}  // namespace capsule::compare
