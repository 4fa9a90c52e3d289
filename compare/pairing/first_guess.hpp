#pragma once
// First guesses of the 3D steady solve (DESIGN section 12): in the circular pore up to level 3
// the axisymmetric steady shape, mapped onto the 3D mesh material point by material point;
// in the square pore from level 3 on, and in the circular one from level 4 on, the steady
// shape one level coarser interpolated onto the mesh (grid sequencing: the transient is
// time-stepped where it is cheap, and at level 4 each Newton shift costs a dear LU).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/physics/scene.hpp"
#include "common/run/driver.hpp"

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

/// The shape x_coarse of the capsule mesh of level `coarse` (radius a) interpolated onto the
/// mesh of level `fine`: each fine node, on the reference sphere, is placed where the coarse
/// P2 element it lies in (along its radius) puts that reference point. Empty if a fine node
/// lies in no coarse element (not seen: the corner triangles close the sphere).
std::vector<double> refine_shape(int coarse, int fine, double a,
                                 const std::vector<double>& x_coarse);

/// The verified steady shape of s at level s.mesh - 1 (its own `--steady` run, the wall mesh
/// of that level, in the circular pore from the axisymmetric guess) refined onto level s.mesh;
/// empty state when that run does not end steady.
/// Its progress lines, prefixed by the level, go to `progress` if given.
FirstGuess coarse_first_guess(const common::Scene& s,
                              const std::function<void(const std::string&)>& progress = {});

/// The steady shape of the finished 3D run in `dir` (the `shape` of its result.h5) as the
/// first guess of s (continuation: a neighbouring Ca of a sweep's row). The run must be of
/// the same pore and a/ell, steady, at level s.mesh (taken as it is) or s.mesh - 1 (refined).
/// Empty state, and `problem` saying why, when dir cannot serve.
FirstGuess folder_first_guess(const common::Scene& s, const std::filesystem::path& dir,
                              std::string& problem);

/// The first guess a `--steady` 3D run starts from, into c, as `capsule run` chooses it: up
/// to level 3 in the circular pore the axisymmetric shape; in the square pore from level 3
/// on, and in the circular one from level 4 on, the coarser level's steady shape (not when
/// resuming). Nothing for other runs. Says what it chose on stderr unless s.quiet.
void set_first_guess(const common::Scene& s, common::RunControl& c, bool resuming);

}  // namespace capsule::compare
