#pragma once
// Outcome detectors of DESIGN section 8, fed with the run history at regular samples.

#include <optional>
#include <string_view>
#include <vector>

namespace capsule::common {

enum class Outcome { Steady, ContinuousElongation, Diverged, TimeLimit };
std::string_view outcome_name(Outcome o);

struct OutcomeCriteria {
  /// steady: area varies by less than steady_area_tol (relative to the initial area
  /// 4 pi a^2) over a time window steady_window (section 2.3: 5e-4 over tV/ell = 1).
  double steady_area_tol = 5e-4;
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
  double elongation_persistence = 0.8;
  double max_length = 1e9;
  double max_area = 1e9;
  /// diverged: relative volume drift beyond this.
  double volume_tol = 2e-2;
};

struct Sample {
  double t;
  double area;    // relative to the initial area
  double volume;  // relative to the initial volume
  double length;  // L in ell
  bool finite;    // no NaN/Inf and no inverted element
};

/// Feed samples in time order; `check` returns an outcome as soon as one holds.
class OutcomeDetector {
 public:
  explicit OutcomeDetector(OutcomeCriteria c = {}) : c_(c) {}
  void add(const Sample& s) { samples_.push_back(s); }
  std::optional<Outcome> check() const;
  const std::vector<Sample>& samples() const { return samples_; }
  const OutcomeCriteria& criteria() const { return c_; }

 private:
  OutcomeCriteria c_;
  std::vector<Sample> samples_;
};

}  // namespace capsule::common
