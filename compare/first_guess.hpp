#pragma once
// First guesses of the 3D steady solve (DESIGN section 12): in the circular pore the
// axisymmetric steady shape, mapped onto the 3D mesh material point by material point.

#include <string>
#include <vector>

#include "common/driver.hpp"
#include "common/scene.hpp"

namespace capsule::compare {

struct FirstGuess {
  std::vector<double> state;  // the 3D state (node positions, row-major n x 3)
  std::string name;           // what it is, for summary.json
  double wall_seconds = 0;
};

/// The axisymmetric steady shape of the 3D scene s (circular pore) on the 3D mesh of s: each
/// 3D node, at polar angle theta and azimuth phi on the reference sphere, goes where the
/// axisymmetric material point of reference angle theta is, turned by phi. The axisymmetric
/// shape is its own steady solve at level max(3, s.mesh) (at most 4). Empty state when that
/// solve does not end steady.
FirstGuess axisym_first_guess(const common::Scene& s);

/// In the circular pore, the axisymmetric first guess into c (first_guess and its name);
/// false when there is none (square pore, or the axisymmetric solve did not end steady).
bool use_axisym_first_guess(const common::Scene& s, common::RunControl& c);

}  // namespace capsule::compare
