#pragma once
// Whole-contour inference (issue 30 item 3): the measured side view of a capsule, points of
// its edge in the channel's frame, against a model profile at (a/ell, Ca).
//
// The model profile is the yz profile of a run sampled at reference angles theta / pi =
// k / (kProfileSamples - 1) (database.csv's profile columns, results.hpp profile_samples),
// front pole to rear pole, z from the centre of mass. Between the samples it is monotone
// cubic in theta (PCHIP, database.hpp) and drawn as a fine polyline. A measured point (y, z)
// is compared through (|y|, z - z0): the image's two halves fold onto one, and the axial
// position z0 of the centre of mass in the image is a nuisance, fitted at each (a/ell, Ca)
// by Gauss-Newton on the distances (z0 enters every distance; profiled out, it leaves a
// residual of (a/ell, Ca) alone). Each residual is the point's distance to the curve over
// its standard uncertainty: the measurement's and the model's own error of the profile.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace capsule::compare {

/// Measured edge points of one capsule, in ell; `error` one standard uncertainty of each
/// point's position normal to the edge (isotropic), in ell.
struct Contour {
  std::vector<double> y, z;
  double error = 0;
  std::size_t size() const { return y.size(); }
};

/// A contour file: a CSV with a header naming columns `z` and `y` (any order, other columns
/// ignored), lengths in ell, or in micrometres when half_width_um > 0 (then divided by it).
/// Throws std::runtime_error with a one-line reason (no file, no such columns, fewer than
/// kMinContourPoints points, a non-finite value).
Contour read_contour(const std::filesystem::path& file, double half_width_um);

/// A contour needs enough points to pin its size and shape: a few per side.
inline constexpr std::size_t kMinContourPoints = 8;

/// The model curve of profile samples (y at [k], z at [kProfileSamples + k]), as a polyline of
/// `refine` segments per sample interval.
struct ProfileCurve {
  std::vector<double> y, z;  // the polyline's vertices, front pole first
};
ProfileCurve profile_curve(const std::vector<double>& samples, int refine = 4);

/// The distances of the contour's points (|y|, z - z0) to the curve, each over
/// sigma = sqrt(c.error^2 + e^2), e the model's error (per profile sample, sample_error, linear
/// between samples at the point's nearest place; empty: none), with z0 fitted; z0 into *shift
/// and the likelihood's normalisation, the sum of ln(sigma^2 / c.error^2), into *norm when given.
std::vector<double> contour_residuals(const ProfileCurve& curve, const Contour& c,
                                      const std::vector<double>& sample_error,
                                      double* shift = nullptr, double* norm = nullptr);

/// Points of the contour of a profile: n points evenly spaced along its arc (both poles
/// included), shifted by z0 along the axis; for synthetic measurements and the figures.
Contour sample_contour(const ProfileCurve& curve, int n, double z0);

}  // namespace capsule::compare
