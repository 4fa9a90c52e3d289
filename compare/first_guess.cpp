#include "compare/first_guess.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "axisym/run.hpp"
#include "threed/mesh.hpp"

namespace capsule::compare {

FirstGuess axisym_first_guess(const common::Scene& s) {
  FirstGuess g;
  common::Scene a = s;
  a.model = common::ModelKind::Axisym;
  a.mesh = std::clamp(s.mesh, 3, 4);
  a.steady_solve = true;
  a.quiet = true;
  a.threads = 1;
  const common::RunResult r = axisym::run(a);
  g.wall_seconds = r.wall_seconds;
  if (r.outcome != common::Outcome::Steady) return g;
  axisym::Model model(axisym::model_options(a));
  model.unpack(r.state.data());
  const axisym::Meridian& mer = model.meridian();
  const int ne = mer.elements();
  const threed::SurfaceMesh sphere = threed::icosphere(s.mesh, s.size_ratio);
  g.state.resize(3 * static_cast<std::size_t>(sphere.nodes()));
  for (int i = 0; i < sphere.nodes(); ++i) {
    const Eigen::Vector3d x = sphere.x.row(i).transpose();
    // Node k of the meridian sits at reference angle k pi / ne; the spline is uniform in it.
    const double theta = std::acos(std::clamp(x.z() / x.norm(), -1.0, 1.0));
    const double u = theta / std::numbers::pi * ne;
    const int e = std::clamp(static_cast<int>(u), 0, ne - 1);
    const axisym::MeridianPoint p = mer.eval(e, u - e);
    const double phi = std::atan2(x.y(), x.x());
    g.state[3 * i] = p.r * std::cos(phi);
    g.state[3 * i + 1] = p.r * std::sin(phi);
    g.state[3 * i + 2] = p.z;
  }
  char name[160];
  std::snprintf(name, sizeof name,
                "the axisymmetric steady shape (level %d, %.1f s) mapped onto the 3D mesh", a.mesh,
                r.wall_seconds);
  g.name = name;
  return g;
}

bool use_axisym_first_guess(const common::Scene& s, common::RunControl& c) {
  if (s.pore != common::PoreKind::Circle) return false;
  const FirstGuess g = axisym_first_guess(s);
  c.first_guess = g.state;
  c.first_guess_name = g.state.empty() ? "" : g.name;
  return !g.state.empty();
}

}  // namespace capsule::compare
