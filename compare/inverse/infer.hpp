#pragma once
// capsule infer (issue 12 item 4; the paper's section 4.4): the size ratio a/ell and the
// capillary number Ca of a capsule from its measured steady profile (length L, apparent
// size a_app, optionally the axial length L_a) and velocity, and from them the membrane's
// shear modulus G_s = mu v_O / ((v_O / V) Ca) (eqs. 4.4-4.5).
//
// Method: weighted least squares over (a/ell, Ca) of the measured metrics against a forward
// model, Gauss-Newton with Levenberg damping from the best point of a coarse search;
// uncertainties by linear propagation, (J^T W J)^-1, with W the inverse variances of the
// measurement errors plus the forward model's own error (the database's interpolation
// error, estimated by leaving each grid point out). The forward model is either a
// database.csv of `capsule sweep` (the square pore: each 3D case costs minutes) or the
// axisymmetric model itself, solved at each (a/ell, Ca) (the circular pore: a steady solve
// takes about a second, so the inverse problem is solved directly; DESIGN: no more model
// than the scene needs).

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/physics/scene.hpp"
#include "compare/inverse/contour.hpp"
#include "compare/sweep/database.hpp"

namespace capsule::compare {

/// The metrics the inversion compares, in the order of their index.
enum InferMetric { kLength = 0, kApparentSize, kAxialLength, kVelocityRatio, kInferMetrics };

using MetricVector = std::array<double, kInferMetrics>;

/// Metrics at (a/ell, Ca), or nullopt outside the model's domain.
class ForwardModel {
 public:
  virtual ~ForwardModel() = default;
  virtual std::optional<MetricVector> at(double a, double ca) = 0;
  /// The model's own error of each metric near (a, ca) (0 for a model solved directly).
  virtual MetricVector model_error(double a, double ca) const = 0;
  /// The yz profile at (a, Ca) as profile samples (results.hpp profile_samples), or nullopt
  /// where the model has none.
  virtual std::optional<std::vector<double>> profile_at(double /*a*/, double /*ca*/) {
    return std::nullopt;
  }
  /// The model's own error of each profile sample at (a, ca) (results.hpp profile_samples,
  /// front pole first), in ell (a distance); empty for none. Continuous in (a, Ca): a contour's
  /// likelihood counts it once per point.
  virtual std::vector<double> profile_error(double /*a*/, double /*ca*/) const { return {}; }
  virtual bool has_profiles() const { return false; }
  /// The points where the model is data (a database's grid), for the fit's extra starts.
  virtual std::vector<std::array<double, 2>> grid_points() const { return {}; }
  /// Where at() may answer: a/ell and Ca ranges.
  virtual std::array<double, 4> domain() const = 0;
  virtual std::string name() const = 0;
  /// Points of a first search (a, Ca), cheap for a database, few for a solved model.
  virtual std::vector<std::array<double, 2>> search_points() const = 0;
  /// The model the first search evaluates (a database standing in for a solved model).
  virtual ForwardModel& search_model() { return *this; }
  virtual int evaluations() const = 0;
  /// Whether the model answers in microseconds (a database): the intervals then come from the
  /// posterior on a grid (posterior.hpp), not from linear propagation.
  virtual bool answers_fast() const { return false; }
  /// Why the model stopped answering (its budget of solves ran out), or empty.
  virtual std::string exhausted() const { return {}; }
};

/// A sweep's database.csv (steady rows only) interpolated by monotone cubics (PCHIP) in Ca
/// along each a/ell, then across a/ell (GridTable, database.hpp); with its profile columns,
/// where the file has them, for contour inference.
class DatabaseModel final : public ForwardModel {
 public:
  /// Reads `file`; throws std::runtime_error with a one-line reason if it cannot.
  explicit DatabaseModel(const std::filesystem::path& file);
  std::optional<MetricVector> at(double a, double ca) override;
  MetricVector model_error(double a, double ca) const override;
  std::optional<std::vector<double>> profile_at(double a, double ca) override;
  std::vector<double> profile_error(double a, double ca) const override;
  std::array<double, 4> domain() const override;
  std::string name() const override;
  std::vector<std::array<double, 2>> search_points() const override;
  int evaluations() const override { return evaluations_; }
  bool answers_fast() const override { return true; }
  /// The largest leave-one-out error of each metric over the grid (each point predicted
  /// without itself and without its a/ell).
  MetricVector interpolation_error() const;
  std::size_t rows() const { return rows_; }
  /// Whether the file has the profile columns (profile_y_k, profile_z_k) of every charted row.
  bool has_profiles() const override { return profiles_ != nullptr; }
  std::vector<std::array<double, 2>> grid_points() const override { return metrics_->nodes(); }

 private:
  std::filesystem::path file_;
  std::unique_ptr<GridTable> metrics_, profiles_;
  std::size_t rows_ = 0;
  int evaluations_ = 0;
};

/// The axisymmetric model solved (`--steady`) at each (a/ell, Ca), level `mesh`; results
/// cached. Starts its search from `start` (a database of the same pore) when given.
class AxisymModel final : public ForwardModel {
 public:
  AxisymModel(const common::Scene& base, std::shared_ptr<DatabaseModel> start,
              int max_solves = kMaxSolves);
  std::optional<MetricVector> at(double a, double ca) override;
  MetricVector model_error(double, double) const override { return {}; }
  std::array<double, 4> domain() const override;
  std::string name() const override;
  std::vector<std::array<double, 2>> search_points() const override;
  ForwardModel& search_model() override {
    return start_ ? static_cast<ForwardModel&>(*start_) : *this;
  }
  int evaluations() const override { return evaluations_; }
  std::string exhausted() const override;
  /// The direct fit's budget: steady solves, and wall seconds over them all. A fit far from
  /// the model's shapes (a_app 1.4 at level 1) ran for minutes without an answer.
  static constexpr int kMaxSolves = 200;
  static constexpr double kMaxSeconds = 900.0;

 private:
  common::Scene base_;
  std::shared_ptr<DatabaseModel> start_;
  std::vector<std::pair<std::array<double, 2>, std::optional<MetricVector>>> cache_;
  int max_solves_;
  int evaluations_ = 0;
  double seconds_ = 0.0;  // in the solves
};

/// The standard uncertainties `capsule infer` assumes where none is given, for a user who
/// measures from an image: one pixel for the lengths of an image with 50 pixels across the
/// half-width ell (the resolution of the paper's section 4.4 images), half a pixel for a_app
/// (the revolved profile averages the edge over the whole contour), 1 % for velocities.
namespace assumed_error {
constexpr double kLength = 0.02;        // L, L_a, in ell
constexpr double kApparentSize = 0.01;  // a_app, in ell
constexpr double kRelative = 0.01;      // v_O, V, v_O / V, relative
}  // namespace assumed_error

struct Measured {
  double value = NAN;
  double error = 0;  // one standard uncertainty, same unit
  bool given() const { return value == value; }
};

struct InferInput {
  std::array<Measured, kInferMetrics> metric;  // L/ell, a_app/ell, L_a/ell, v_O/V
  std::optional<Contour> contour;              // the measured edge (contour.hpp)
  Measured velocity;                           // v_O, m/s
  Measured viscosity;                          // mu, Pa s
  Measured mean_velocity;                      // V, m/s
};

struct InferResult {
  std::string status;   // ok | outside_database | ill_posed | no_solution
  std::string message;  // why, for people
  double a = NAN, a_error = NAN, ca = NAN, ca_error = NAN;
  double velocity_ratio = NAN, velocity_ratio_error = NAN;  // v_O / V of the model
  double shear_modulus = NAN, shear_modulus_error = NAN;    // G_s, N/m
  /// How the errors were found: "posterior" (a fast model: the errors are half the 68 %
  /// intervals below) or "linear propagation" ((J^T J)^-1 at the answer, intervals empty).
  std::string interval_method;
  /// Equal-tailed intervals: 68.27 % in [0], [1], 95.45 % in [2], [3] (NaN: none).
  std::array<double, 4> a_interval{NAN, NAN, NAN, NAN}, ca_interval{NAN, NAN, NAN, NAN},
      shear_modulus_interval{NAN, NAN, NAN, NAN};
  double misfit = NAN;  // RMS of the weighted residuals at the answer
  double chi2 = NAN;    // their sum of squares (with a contour's normalisation: -2 ln L)
  /// ln of the posterior's evidence over the model's domain (posterior.hpp; NaN without one).
  double log_evidence = NAN;
  /// With a contour: the fitted profile's samples (results.hpp profile_samples), the axial
  /// position of its centre of mass in the contour's frame (ell), and the RMS distance of the
  /// points to it (ell).
  std::vector<double> fitted_profile;
  /// The posterior's fine grid (a/ell, Ca, chi^2 above its minimum), for the figure.
  std::vector<std::array<double, 3>> posterior_grid;
  /// Other (a/ell, Ca) that fit nearly as well, and their RMS misfit (a fast model only).
  std::vector<std::array<double, 3>> other_solutions;
  double contour_shift = NAN, contour_rms = NAN;
  MetricVector fitted{};
  int evaluations = 0;
  std::string model;
};

/// How infer finds its intervals: the posterior where the model answers fast, else linear
/// propagation (Automatic); or linear propagation always (for the coverage study's comparison).
enum class IntervalMethod { Automatic, Linear };

InferResult infer(ForwardModel& model, const InferInput& in,
                  IntervalMethod method = IntervalMethod::Automatic);

}  // namespace capsule::compare
