#pragma once
// The pore wall of section 2.4: the lateral surface of a prism 16 ell long with a circular
// or square cross-section (corners rounded by an arc of about one mesh size), refined over
// the central 4 ell, and the exit section S2 for the dP term of eqs. (2.10), (2.15). Flat
// triangles carrying a linear (P1) traction, collocated at the nodes.

#include <array>
#include <vector>

#include "threed/mesh.hpp"
#include "threed/single_layer.hpp"

namespace capsule::threed {

enum class PoreShape { Circle, Square };

struct FlatMesh {
  Points x;
  std::vector<std::array<int, 3>> tri;
  /// Rotational symmetry about the z axis (pore_wall): nodes k * ring + j in rings of `ring`,
  /// elements in the same pattern on every ring step, and a turn by 2 pi / rotations maps
  /// node j of a ring to node j + ring / rotations. rotations = 1: none known.
  int ring = 0, rotations = 1;
  int nodes() const { return static_cast<int>(x.rows()); }
  int elements() const { return static_cast<int>(tri.size()); }
};

struct WallOptions {
  PoreShape shape = PoreShape::Circle;
  double half_length = 8.0;  // the prism spans |z| <= 8 (16 ell)
  double fine = 0.14;        // mesh size over the central |z| <= fine_half
  double fine_half = 2.0;
  double coarse = 0.22;  // mesh size towards the ends
};

/// Lateral wall; normals (by vertex order) point into the fluid, towards the axis.
FlatMesh pore_wall(const WallOptions& o);
/// Exit section at z = +half_length (normal +e_z).
FlatMesh exit_section(const WallOptions& o);

/// Sources (quadrature points of every element, weighted by area and the P1 density f) of a
/// flat mesh, for stokeslet_sum.
PointSources flat_sources(const FlatMesh& m, const Points& f);
/// The same with the degree-2 rule on the elements marked coarse (far from every target).
PointSources flat_sources(const FlatMesh& m, const Points& f, const std::vector<char>& coarse);

/// u_i = int_W J(y - t_i) . f(y) dS(y) at targets, f nodal (P1); `self` when the targets
/// are the mesh nodes themselves (singular elements by a Duffy rule at the vertex).
Points flat_single_layer(const FlatMesh& m, const Points& f, const Points& targets, bool self);

/// The matrix of flat_single_layer on the mesh nodes (3 n x 3 n, node-major).
Eigen::MatrixXd flat_self_matrix(const FlatMesh& m);
/// Its rows for the target nodes `targets` (3 |targets| x 3 n, in their order).
Eigen::MatrixXd flat_self_rows(const FlatMesh& m, const std::vector<int>& targets);

/// Cross-section outline (counter-clockwise) and undisturbed axial velocity (mean 1).
double pore_axial_velocity(PoreShape shape, double x, double y);

}  // namespace capsule::threed
