#pragma once
// Single-layer integrals of the Stokeslet over a curved P2 surface carrying a P2 density:
//   u(x) = int_S J(y - x) . q(y) dS(y).
// Far elements by a Dunavant rule, summed for all targets at once (the hot loop); elements
// near a target by adaptive subdivision; elements holding the target node by a Duffy rule
// around the node (the 1/r singularity cancels against the Jacobian of the collapse).

#include "threed/mesh.hpp"

namespace capsule::threed {

struct SingleLayerOptions {
  int regular_degree = 5;    // Dunavant degree of the far-field rule (7 points)
  int duffy_points = 8;      // Gauss-Legendre points per direction of the Duffy rule
  double near_factor = 2.5;  // near: target closer than this many element radii
};

/// u at every node of the surface (topology `mesh`, positions x, nodal density q).
Points single_layer_at_nodes(const SurfaceMesh& mesh, const Points& x, const Points& q,
                             const SingleLayerOptions& o = {});

/// Sources of the far-field sum: positions and weighted densities (w dS q), one per
/// quadrature point, as structure of arrays.
struct PointSources {
  std::vector<double> x, y, z, fx, fy, fz;
  int size() const { return static_cast<int>(x.size()); }
};

/// sum_s J(y_s - t) . f_s at one target t: the hot loop of every Stokes operator.
Eigen::Vector3d stokeslet_sum(const PointSources& s, double tx, double ty, double tz);

/// The operator of single_layer_at_nodes as a matrix: u = A q with node-major indices
/// 3 i + c (for the Jacobian of implicit time stepping).
Eigen::MatrixXd single_layer_matrix(const SurfaceMesh& mesh, const Points& x,
                                    const SingleLayerOptions& o = {});

/// Rows 3 first ... 3 (first + count) - 1 of single_layer_matrix (the targets first ...
/// first + count - 1), for operators too large to hold whole in double precision (3D level
/// 4: 7.5 GB).
Eigen::MatrixXd single_layer_rows(const SurfaceMesh& mesh, const Points& x, int first, int count,
                                  const SingleLayerOptions& o = {});

/// u at targets that are not nodes of the surface (inside, outside or near it).
Points single_layer_at(const SurfaceMesh& mesh, const Points& x, const Points& q,
                       const Points& targets, const SingleLayerOptions& o = {});

}  // namespace capsule::threed
