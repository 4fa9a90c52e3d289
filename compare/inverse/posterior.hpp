#pragma once
// The intervals of `capsule infer` over a database (infer.hpp): the posterior of (a/ell, ln Ca)
// given the measurements, on a grid, with a flat prior over the database's charted domain. Its
// marginals give equal-tailed intervals of a/ell, Ca and G_s that keep their probability where
// linear propagation does not: where L hardly changes with Ca (small a/ell, small Ca) the
// likelihood is a long, curved ridge, and (J^T J)^-1 at the best point under-covers the truth
// (`capsule study coverage`, docs/validation.md). A database answers in microseconds, so a grid of
// some 10^4 points costs a fraction of a second; a model solved at each point (the circular
// pore's) cannot afford it and keeps linear propagation.

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

namespace capsule::compare {

/// Equal-tailed intervals of one quantity: probability 0.6827 in [lo1, hi1] and 0.9545 in
/// [lo2, hi2] (one and two standard deviations of a Gaussian).
struct Interval {
  double lo1 = 0, hi1 = 0, lo2 = 0, hi2 = 0;
};

/// At (a, ln Ca): chi^2 of the weighted residuals; ln G_s there without its own noise (mu, v_O
/// or V as measured: its spread is `ln_gs_sigma`); and the likelihood's normalisation, sum of
/// ln(sigma^2 / s^2) over the residuals (sigma the whole uncertainty, s the measurement's
/// alone), which charges a model for its own error; nullopt outside the model.
using PosteriorPoint = std::function<std::optional<std::array<double, 3>>(double a, double ln_ca)>;

struct GridPosterior {
  bool valid = false;  // the model answered somewhere
  Interval a, ln_ca, ln_gs;
  int points = 0;  // where the posterior was evaluated
  /// ln of the evidence: the likelihood exp(-(chi^2 + normalisation) / 2) averaged over the
  /// prior (flat in a/ell and ln Ca over the charted domain), for comparing models (laws) on
  /// the same measurements. Without the normalisation a database that claims a larger error
  /// would win by it. The intervals leave the metrics' out (within one database it only
  /// follows the steps of their error estimate across grid lines); a contour's is in chi^2
  /// already (its error is continuous, and without it the posterior leans to where the model
  /// is worst known).
  double log_evidence = NAN;
  /// The fine grid: a/ell, ln Ca and chi^2 above its minimum, for the figure of the region.
  std::vector<std::array<double, 3>> fine;
};

/// The posterior exp(-chi^2 / 2) over the box [a_lo, a_hi] x [ln_ca_lo, ln_ca_hi]: a coarse
/// grid over the whole box, then a fine one over the part that holds its mass; ln G_s from
/// the mixture of Gaussians of spread ln_gs_sigma about each point's value.
GridPosterior grid_posterior(const PosteriorPoint& f, const std::array<double, 4>& box,
                             double ln_gs_sigma);

}  // namespace capsule::compare
