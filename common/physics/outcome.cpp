// Outcome detection (DESIGN section 8) on the sampled run history.

#include "common/physics/outcome.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>

namespace capsule::common {

namespace {

bool is_finite(const Sample& s) {
  return s.finite && std::isfinite(s.t) && std::isfinite(s.area) && std::isfinite(s.volume) &&
         std::isfinite(s.length);
}

// The sample whose time is nearest to t (samples sorted by time).
const Sample& nearest(const std::vector<Sample>& v, double t) {
  auto it = std::lower_bound(v.begin(), v.end(), t,
                             [](const Sample& s, double time) { return s.t < time; });
  if (it == v.end()) return v.back();
  if (it == v.begin()) return *it;
  const auto prev = std::prev(it);
  return (t - prev->t <= it->t - t) ? *prev : *it;
}

}  // namespace

std::string_view outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Steady:
      return "steady";
    case Outcome::ContinuousElongation:
      return "continuous_elongation";
    case Outcome::ContinuousDeformation:
      return "continuous_deformation";
    case Outcome::Diverged:
      return "diverged";
    case Outcome::TimeLimit:
      return "time_limit";
    case Outcome::UnstableEquilibrium:
      return "unstable_equilibrium";
    case Outcome::Stalled:
      return "stalled";
  }
  std::abort();
}

double OutcomeDetector::steady_residual() const {
  if (samples_.empty()) return NAN;
  const Sample& last = samples_.back();
  const double t0 = last.t - c_.steady_window;
  if (samples_.front().t > t0 + 1e-9 * c_.steady_window) return NAN;
  double amin = last.area, amax = last.area, vmax = 0.0;
  for (auto it = samples_.rbegin(); it != samples_.rend() && it->t >= t0 - 1e-9; ++it) {
    amin = std::min(amin, it->area);
    amax = std::max(amax, it->area);
    vmax = std::max(vmax, std::isnan(it->normal_velocity) ? INFINITY : it->normal_velocity);
  }
  return c_.steady_criterion == SteadyCriterion::Area ? amax - amin : vmax;
}

bool OutcomeDetector::grows_steadily(double Sample::*value, double min_rate) const {
  const Sample& last = samples_.back();
  const double w = c_.elongation_window;
  if (samples_.front().t > last.t - 2.0 * w) return false;
  const Sample& s0 = nearest(samples_, last.t - 2.0 * w);
  const Sample& s1 = nearest(samples_, last.t - w);
  auto rate = [&](const Sample& a, const Sample& b) {
    return b.t > a.t ? (b.*value - a.*value) / (b.t - a.t) : 0.0;
  };
  const double early = rate(s0, s1), late = rate(s1, last);
  // It must also grow at every sample of both windows: a transient that first shortens the
  // capsule (pre-deformed start) then recovers is not an elongation.
  for (auto it = samples_.rbegin(); it + 1 != samples_.rend() && it->t > s0.t; ++it)
    if ((*it).*value < (*(it + 1)).*value - 1e-9 * std::abs((*it).*value)) return false;
  return early > min_rate && late > min_rate && late >= c_.elongation_persistence * early;
}

std::optional<Outcome> OutcomeDetector::check() const {
  if (samples_.empty()) return std::nullopt;
  const Sample& last = samples_.back();
  if (!is_finite(last) || std::abs(last.volume - 1.0) > c_.volume_tol) return Outcome::Diverged;
  if (last.length > c_.max_length || last.area > c_.max_area) return Outcome::ContinuousElongation;

  if (last.t >= c_.steady_not_before + c_.steady_window && steady_residual() < c_.steady_tol)
    return Outcome::Steady;

  // Continuous elongation (length) or deformation (area): the growth rate stays above the
  // threshold over two consecutive windows and does not decay the way an approach to a
  // steady state does.
  if (grows_steadily(&Sample::length, c_.elongation_rate)) return Outcome::ContinuousElongation;
  if (grows_steadily(&Sample::area, c_.deformation_rate)) return Outcome::ContinuousDeformation;
  return std::nullopt;
}

}  // namespace capsule::common
