#pragma once
// Outcome detectors of DESIGN section 8, fed with the run history at regular samples.

#include <optional>
#include <string_view>
#include <vector>

namespace capsule::common {

/// UnstableEquilibrium: a steady solve (`--steady`) found a shape that does not move but that
/// time stepping leaves (an eigenvalue with positive real part, or a verification run that
/// left it): not the steady state of the flow.
/// Stalled: the run stopped making progress in model time (its steps fell to the smallest
/// step, or no step was accepted over the run's watchdog span); the note says why.
enum class Outcome {
  Steady,
  ContinuousElongation,
  ContinuousDeformation,
  Diverged,
  TimeLimit,
  UnstableEquilibrium,
  Stalled
};
std::string_view outcome_name(Outcome o);

/// What "steady" looks at. Shape: the largest normal velocity of the membrane in the
/// capsule's frame stays below the tolerance (in V) over the window; valid in shear too,
/// where the material tank-treads but the shape does not move. Area: the paper's (section
/// 2.3), the area range over the window relative to 4 pi a^2; weak where the whole
/// deformation is small (it stops a/R = 0.7, Ca = 0.01 well short of its t = 30 shape).
enum class SteadyCriterion { Shape, Area };
/// 3e-4 V: below it the axisymmetric reference cases match their t = 30 state closely; 1e-4
/// is not reached where the BDF solution jitters at its tolerance (docs/validation.md).
inline constexpr double kShapeTolerance = 3e-4;
inline constexpr double kPaperAreaTolerance = 5e-4;

struct OutcomeCriteria {
  SteadyCriterion steady_criterion = SteadyCriterion::Shape;
  double steady_tol = kShapeTolerance;
  double steady_window = 1.0;
  /// Earliest time at which steadiness may be declared (lets a scene delay it, e.g.
  /// until the capsule has entered the pore).
  double steady_not_before = 0.0;
  /// continuous elongation: over the last two windows of elongation_window, the length
  /// grew at every sample, at a rate above elongation_rate (ell per unit time) in both, and
  /// the later rate is at least elongation_persistence times the earlier one (an
  /// exponential approach to a steady length with a time constant below
  /// elongation_window / ln(1 / persistence), 13 time units here, decays faster than
  /// that); or the length exceeds max_length, or the area (relative) exceeds max_area:
  /// either bounds the deformation of every steady shape of a search (camax).
  double elongation_window = 3.0;
  double elongation_rate = 0.01;
  /// continuous deformation: the same test on the area (relative, per unit time), for a
  /// capsule whose rear caves in while it shortens: the length test misses it before the
  /// integrator stalls (axisymmetric, a/R = 1.1, Ca = 0.1125).
  double deformation_rate = 0.01;
  double elongation_persistence = 0.8;
  double max_length = 1e9;
  double max_area = 1e9;
  /// diverged: relative volume drift beyond this.
  double volume_tol = 2e-2;
};

struct Sample {
  double t;
  double area;                   // relative to the initial area
  double volume;                 // relative to the initial volume
  double length;                 // L in ell
  bool finite;                   // no NaN/Inf and no inverted element
  double normal_velocity = 0.0;  // shape residual, in V
};

/// Feed samples in time order; `check` returns an outcome as soon as one holds.
class OutcomeDetector {
 public:
  explicit OutcomeDetector(OutcomeCriteria c = {}) : c_(c) {}
  void add(const Sample& s) { samples_.push_back(s); }
  std::optional<Outcome> check() const;
  const std::vector<Sample>& samples() const { return samples_; }
  /// The two-window growth test of the elongation criterion on one sampled value.
  bool grows_steadily(double Sample::*value, double min_rate) const;
  const OutcomeCriteria& criteria() const { return c_; }
  /// The steady criterion's value over the last window (largest normal velocity or area
  /// range), or NaN before the history covers a window: the residual summary.json reports.
  double steady_residual() const;
  /// No steady verdict before time t (a verdict that its check rejected waits for more).
  void defer_steady(double t) { c_.steady_not_before = t - c_.steady_window; }

 private:
  OutcomeCriteria c_;
  std::vector<Sample> samples_;
};

}  // namespace capsule::common
