#include "compare/pairing/first_guess.hpp"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "axisym/run.hpp"
#include "common/run/io.hpp"
#include "threed/mesh.hpp"
#include "threed/run.hpp"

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

std::vector<double> refine_shape(int coarse, int fine, double a,
                                 const std::vector<double>& x_coarse) {
  const threed::SurfaceMesh c = threed::icosphere(coarse, a), f = threed::icosphere(fine, a);
  std::vector<double> x(3 * static_cast<std::size_t>(f.nodes()));
  for (int i = 0; i < f.nodes(); ++i) {
    const Eigen::Vector3d p = f.x.row(i).transpose();
    bool found = false;
    // The element whose flat corner triangle the ray through p crosses (barycentric xi, eta
    // of the crossing); the P2 map of the reference sphere differs from that flat one by
    // O(h^2), which the steady solve takes out.
    for (int e = 0; e < c.elements(); ++e) {
      const auto& t = c.tri[e];
      const Eigen::Vector3d o = c.x.row(t[0]).transpose();
      Eigen::Matrix3d m;
      m << c.x.row(t[1]).transpose() - o, c.x.row(t[2]).transpose() - o, -p;
      const Eigen::Vector3d s = m.partialPivLu().solve(-o);
      const double tol = 1e-9;
      // (Written so that a ray parallel to the triangle, a NaN solution, is no crossing.)
      if (!(s.z() > 0 && s.x() >= -tol && s.y() >= -tol && s.x() + s.y() <= 1 + tol)) continue;
      const threed::P2Basis b = threed::p2_basis(s.x(), s.y());
      for (int k = 0; k < 3; ++k) {
        double v = 0;
        for (int l = 0; l < 6; ++l) v += b.n[l] * x_coarse[3 * t[l] + k];
        x[3 * i + k] = v;
      }
      found = true;
      break;
    }
    // A node no element covers would sit at the origin: no guess rather than a wrong one.
    if (!found) return {};
  }
  return x;
}

FirstGuess coarse_first_guess(const common::Scene& s,
                              const std::function<void(const std::string&)>& progress) {
  FirstGuess g;
  common::Scene c = s;
  c.mesh = s.mesh - 1;
  c.wall_mesh = 0.0;
  c.steady_solve = true;
  c.quiet = !progress;
  common::RunControl control;
  if (progress)
    control.progress = [&](const std::string& line) {
      progress("level " + std::to_string(c.mesh) + ": " + line);
    };
  if (c.pore == common::PoreKind::Circle) use_axisym_first_guess(c, control);
  const common::RunResult r = threed::run(c, control);
  g.wall_seconds = r.wall_seconds;
  if (r.outcome != common::Outcome::Steady) return g;
  g.state = refine_shape(c.mesh, s.mesh, s.size_ratio, r.state);
  if (g.state.empty()) return g;
  char name[160];
  std::snprintf(name, sizeof name,
                "the verified steady shape of level %d (%.0f s) interpolated onto level %d", c.mesh,
                r.wall_seconds, s.mesh);
  g.name = name;
  return g;
}

FirstGuess folder_first_guess(const common::Scene& s, const std::filesystem::path& dir,
                              std::string& problem) {
  FirstGuess g;
  const std::filesystem::path h5 = dir / "result.h5";
  if (!std::filesystem::exists(h5)) {
    problem = h5.string() + " does not exist";
    return g;
  }
  common::H5Contents c;
  try {
    c = common::read_h5(h5, {"shape/nodes"});
  } catch (const std::exception& e) {
    problem = "no final shape in it (" + std::string(e.what()) + ")";
    return g;
  }
  auto text = [&](const char* k) {
    const auto it = c.attrs.find(k);
    const std::string* v = it == c.attrs.end() ? nullptr : std::get_if<std::string>(&it->second);
    return v ? *v : std::string();
  };
  auto number = [&](const char* k) -> double {
    const auto it = c.attrs.find(k);
    if (it == c.attrs.end()) return NAN;
    if (const double* d = std::get_if<double>(&it->second)) return *d;
    if (const long* l = std::get_if<long>(&it->second)) return double(*l);
    return NAN;
  };
  const int level = static_cast<int>(number("mesh_level"));
  const std::string pore(common::name(s.pore));
  if (text("model") != "3d" || text("outcome") != "steady" || text("pore") != pore ||
      number("size_ratio") != s.size_ratio || (level != s.mesh && level != s.mesh - 1)) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "it holds a %s %s run in the %s pore, a/ell %g, level %d; a steady 3d run "
                  "in the %s pore, a/ell %g, level %d or %d is needed",
                  text("outcome").c_str(), text("model").c_str(), text("pore").c_str(),
                  number("size_ratio"), level, pore.c_str(), s.size_ratio, s.mesh, s.mesh - 1);
    problem = why;
    return g;
  }
  const std::vector<double>& x = c.datasets.at("shape/nodes").data;
  g.state = level == s.mesh ? x : refine_shape(level, s.mesh, s.size_ratio, x);
  if (g.state.size() != 3 * static_cast<std::size_t>(threed::icosphere(s.mesh, 1.0).nodes())) {
    problem = "its shape does not fit the mesh of level " + std::to_string(level);
    g.state.clear();
    return g;
  }
  char name[400];
  // The folder's own name (a sweep's case, a/ell and Ca): no machine's path in summary.json.
  const std::filesystem::path shown = (dir / ".").lexically_normal().parent_path().filename();
  std::snprintf(name, sizeof name, "the steady shape of %s (Ca %g, level %d)%s",
                shown.empty() ? dir.string().c_str() : shown.string().c_str(), number("ca"), level,
                level == s.mesh ? "" : " interpolated onto the mesh");
  g.name = name;
  return g;
}

void set_first_guess(const common::Scene& s, common::RunControl& control, bool resuming) {
  if (!s.steady_solve || s.model != common::ModelKind::ThreeD) return;
  // From level 4 on the circular pore too starts from the level below: from the
  // axisymmetric shape the solve takes several pseudo-time steps, each new shift an LU.
  const bool sequenced = s.pore == common::PoreKind::Square || s.mesh >= 4;
  if (!sequenced) {
    const bool guessed = use_axisym_first_guess(s, control);
    if (!s.quiet)
      std::fprintf(stderr, "%s\n",
                   !guessed ? "the axisymmetric steady solve failed: 3D starts from the "
                              "initial shape"
                            : ("first guess: " + control.first_guess_name).c_str());
  } else if (s.mesh >= 3 && !resuming) {
    // Grid sequencing: the transient is time-stepped where a step is cheap.
    if (!s.quiet) std::fprintf(stderr, "first guess: the steady solve at level %d\n", s.mesh - 1);
    const FirstGuess g = coarse_first_guess(s, control.progress);
    control.first_guess = g.state;
    control.first_guess_name = g.name;
    control.first_guess_is_flow_state = true;
    if (!s.quiet)
      std::fprintf(stderr, "%s\n",
                   g.state.empty() ? "the coarser level did not end steady: the solve starts "
                                     "from the time-stepped state"
                                   : ("first guess: " + g.name).c_str());
  }
}

}  // namespace capsule::compare
