#pragma once
// Synthetic experiments on a sweep database (the coverage and law studies, issue 30): runs of
// the database's own scene at random (a/ell, Ca) off its grid are the known answers, measured
// as an experimentalist would (L, a_app, v_O, or the contour) with stated errors.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "common/physics/scene.hpp"
#include "compare/inverse/infer.hpp"
#include "compare/sweep/database.hpp"

namespace capsule::compare::synthetic {

/// The synthetic experiment's units: mu = 1 Pa s and V = 1 mm/s give G_s = mu V / Ca of
/// 0.007-0.2 N/m over the database (the paper's capsules: about 0.08 N/m).
inline constexpr double kViscosity = 1.0, kMeanVelocity = 1e-3;

/// A uniform deviate in (0, 1) and a standard normal one from a 32-bit Mersenne twister, by
/// hand: the standard distributions are implementation-defined, and the studies must draw the
/// same numbers on every machine.
struct Draws {
  explicit Draws(std::uint32_t seed) : g(seed) {}
  double uniform() { return (double(g()) + 0.5) / 4294967296.0; }
  double normal() {  // Box-Muller, one of the pair
    return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform());
  }
  std::mt19937 g;
};

/// The database's scene, from its first row: every column `capsule sweep` writes that changes
/// the result (t_end is the sweep's, 30). Throws InputError for a file that is no database.
common::Scene database_scene(const std::filesystem::path& file);

struct Point {
  double a, ca;
};
/// `runs` points drawn uniformly in a/ell and in log Ca over the database's domain, kept where
/// its interpolant answers (inside the charted rows), rounded to 3 digits.
std::vector<Point> random_points(DatabaseModel& db, int runs, std::uint32_t seed);
/// The run folder's name of p, a<a/ell>_ca<Ca>.
std::string run_name(const Point& p);
/// v as a CSV field (%.6g; empty when not finite).
std::string cell(double v);

/// The truth of one run: its metrics where the database would chart it, or nothing.
struct Truth {
  bool steady = false;
  double length = NAN, apparent = NAN, velocity_ratio = NAN;
  double parachute = NAN;       // L - L_a: the rear's hollow
  std::vector<double> profile;  // its profile samples (results.hpp), for contour draws
};
Truth truth_of(const nlohmann::json& summary, const std::filesystem::path& dir);

/// A contour drawn from the truth's profile: kContourPoints points evenly along the edge, the
/// capsule anywhere within one ell of the image's origin, each coordinate off by a pixel (the
/// error infer assumes, assumed_error::kLength), with v_O and mu as in measure(). noise false:
/// the truth's own edge at the origin with the same errors, drawing nothing from r.
inline constexpr int kContourPoints = 40;
InferInput measure_contour(const Truth& t, Draws& r, bool noise = true);
/// One synthetic measurement of t as an experimentalist would give it with no error options:
/// L, a_app and v_O with infer's assumed errors, mu exact. noise false: the truth itself.
InferInput measure(const Truth& t, Draws& r, bool noise);

/// The runs of `points` (base's scene at each), from `cache` or run now as `program run`
/// processes (`jobs` at once, none when cached_only); their summaries (null: not run).
std::vector<nlohmann::json> run_points(const std::string& program, const common::Scene& base,
                                       const std::vector<Point>& points,
                                       const std::filesystem::path& cache, int jobs,
                                       bool cached_only, const std::string& label);

}  // namespace capsule::compare::synthetic
