// Figures with gnuplot from the files of a run or comparison folder only (profile.csv,
// cross_section.csv, summary.json), so that `capsule plot DIR` redraws any folder later.

#include "compare/figures.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "common/io.hpp"
#include "compare/gnuplot.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

// One model's run folder as the figures see it.
struct Series {
  std::string folder;  // relative to the figure folder ("." for a run folder)
  std::string label;   // legend: model and mesh
  std::string colour;
  bool lines;  // axisymmetric: a line; 3D: points (the cut through P2 elements)
  nlohmann::json summary;
};

std::string length_unit(const nlohmann::json& summary) {
  const std::string scene = summary.value("scene", "pore");
  if (scene == "shear" || scene == "extension") return "a";
  return summary.value("pore", "circle") == "circle" ? "R" : "{/Symbol l}";
}

// Grey rectangles over the compression zones of the axisymmetric model (or of the only run).
std::string shading(const nlohmann::json& zones) {
  std::ostringstream g;
  int k = 1;
  for (const auto& z : zones) {
    if (!z.is_array() || z.size() != 2 || !z[0].is_number() || !z[1].is_number()) continue;
    g << "set object " << k++ << " rect from " << z[0].get<double>() << ", graph 0 to "
      << z[1].get<double>() << ", graph 1 fc rgb '#d9d9d9' fs solid 1.0 noborder behind\n";
  }
  return g.str();
}

// The circles of fig5b (axisymmetric radius at z = 0 and the tube wall) as a data file:
// gnuplot's parametric mode would fight the equal-aspect plot of the 3D points.
void write_circles(const fs::path& file, double r0) {
  std::vector<double> cx, cy, wx, wy;
  for (int k = 0; k <= 360; ++k) {
    const double t = k * std::numbers::pi / 180.0;
    cx.push_back(r0 * std::cos(t)), cy.push_back(r0 * std::sin(t));
    wx.push_back(std::cos(t)), wy.push_back(std::sin(t));
  }
  common::write_csv(file, {"x_axisym", "y_axisym", "x_wall", "y_wall"}, {cx, cy, wx, wy});
}

// The plot clauses of one profile.csv column pair, a clause per run (mirrored about the
// axis for fig5a): axisymmetric runs as lines, 3D runs as points.
std::string profile_clauses(const std::vector<Series>& series, const std::string& x,
                            const std::string& y, bool mirror, const std::string& suffix,
                            bool dashed = false) {
  std::ostringstream p;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const std::string style =
        s.lines ? (dashed ? "with lines lw 2 dt 2" : "with lines lw 2")
                : (dashed ? "with points pt 6 ps 0.6" : "with points pt 7 ps 0.45");
    p << (k ? ", \\\n     " : "") << "'" << s.folder << "/profile.csv' skip 1 using " << x << ":"
      << y << " " << style << " lc rgb '" << s.colour << "' title '" << s.label << suffix << "'";
    if (mirror)
      p << ", \\\n     '" << s.folder << "/profile.csv' skip 1 using " << x << ":(-$" << y << ") "
        << style << " lc rgb '" << s.colour << "' notitle";
  }
  return p.str();
}

// fig5b's clauses: the 3D cross-sections, then the axisymmetric circle (r0 finite) and the
// wall (circular pore) from fig5b_circles.csv.
std::string cross_clauses(const std::vector<Series>& series, double r0, bool wall) {
  std::ostringstream p;
  bool first = true;
  for (const Series& s : series)
    if (!s.lines) {
      p << (first ? "" : ", ") << "'" << s.folder << "/cross_section.csv' skip 1 using 1:2 "
        << "with points pt 7 ps 0.45 lc rgb '" << s.colour << "' title '" << s.label << "'";
      first = false;
    }
  if (std::isfinite(r0))
    p << ", \\\n     'fig5b_circles.csv' skip 1 using 1:2 with lines lw 2 lc rgb '"
      << series.front().colour << "' title 'axisymmetric radius " << std::round(r0 * 1e4) / 1e4
      << "'";
  if (wall)
    p << ", \\\n     'fig5b_circles.csv' skip 1 using 3:4 with lines lw 3 lc rgb 'black' "
         "title 'wall'";
  return p.str();
}

std::vector<Figure> profile_figures(const std::vector<Series>& series, const std::string& title,
                                    bool cross_section, double r0) {
  const nlohmann::json& ref = series.front().summary;
  const std::string u = length_unit(ref);
  const bool pore = ref.value("scene", "pore") == "pore";
  const nlohmann::json metrics = ref.value("metrics", nlohmann::json::object());
  auto zones = [&metrics](const char* key) {
    return shading(metrics.value(key, nlohmann::json::array()));
  };
  std::vector<Figure> figs;
  figs.push_back({"fig5a",
                  {{"TITLE", title},
                   {"UNIT", u},
                   {"PORE", pore ? "1" : "0"},
                   {"SHADING", zones("compression_z")},
                   {"PROFILES", profile_clauses(series, "3", "2", true, "")}}});
  if (cross_section)
    figs.push_back(
        {"fig5b",
         {{"TITLE", title},
          {"UNIT", u},
          {"CURVES", cross_clauses(series, r0, pore && ref.value("pore", "circle") == "circle")}}});
  figs.push_back(
      {"fig6",
       {{"TITLE", title},
        {"SHADING", zones("compression_theta")},
        {"TENSIONS", profile_clauses(series, "1", "4", false, ", {/Symbol t}_1") + ", \\\n     " +
                         profile_clauses(series, "1", "5", false, ", {/Symbol t}_2", true)}}});
  return figs;
}

std::string label(const nlohmann::json& summary) {
  const std::string model = summary.value("model", "?");
  const int level = summary.value("mesh_level", 0);
  return (model == "3d" ? "3D" : "axisymmetric") + std::string(", level ") + std::to_string(level);
}

}  // namespace

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return {};
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return {};
  }
}

double radius_at_z0_csv(const fs::path& profile_csv) {
  const auto c = read_csv_columns(profile_csv, 3);
  common::Profile p;
  p.theta_over_pi = c[0], p.y = c[1], p.z = c[2];
  return radius_at_z0(p);
}

std::vector<std::vector<double>> read_csv_columns(const fs::path& file, std::size_t n) {
  std::vector<std::vector<double>> cols(n);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string item; std::getline(ss, item, ',');)
      v.push_back(std::strtod(item.c_str(), nullptr));
    if (v.size() < n) continue;
    for (std::size_t k = 0; k < n; ++k) cols[k].push_back(v[k]);
  }
  return cols;
}

double radius_at_z0(const common::Profile& p) {
  // The side of the profile crosses z = 0 (z from the centre of mass) once: the front is
  // at z > 0 and the rear, dimpled or not, at z < 0.
  for (int i = 0; i + 1 < p.size(); ++i)
    if ((p.z[i] >= 0.0) != (p.z[i + 1] >= 0.0)) {
      const double s = p.z[i] / (p.z[i] - p.z[i + 1]);
      return p.y[i] + s * (p.y[i + 1] - p.y[i]);
    }
  return NAN;
}

std::string draw_figures(const fs::path& dir) {
  std::vector<Series> series;
  const nlohmann::json comparison = read_json(dir / "comparison.json");
  if (!comparison.is_null()) {
    for (const char* sub : {"axisym", "threed"}) {
      const nlohmann::json s = read_json(dir / sub / "summary.json");
      if (s.is_null()) return std::string("no ") + sub + "/summary.json in " + dir.string();
      series.push_back(
          {sub, label(s), series.empty() ? "#1f4e9c" : "#c0392b", std::string(sub) == "axisym", s});
    }
  } else {
    const nlohmann::json s = read_json(dir / "summary.json");
    if (s.is_null()) return "no summary.json or comparison.json in " + dir.string();
    series.push_back({".", label(s), "#1f4e9c", s.value("model", "") != "3d", s});
  }
  const nlohmann::json& ref = series.front().summary;
  std::ostringstream title;
  title << (ref.value("scene", "pore") == "pore" ? "a / " + length_unit(ref) : std::string("a"))
        << " = " << ref.value("size_ratio", 0.0) << ", Ca = " << ref.value("ca", 0.0);
  bool cross = false;
  for (const Series& s : series)
    cross = cross || (!s.lines && fs::exists(dir / s.folder / "cross_section.csv"));
  double r0 = NAN;
  if (cross && series.front().lines) {
    r0 = radius_at_z0_csv(dir / series.front().folder / "profile.csv");
  }
  if (cross) write_circles(dir / "fig5b_circles.csv", std::isfinite(r0) ? r0 : 0.0);
  if (!render_figures(dir, "figures.gp",
                      "# written by capsule; redraw with `capsule plot .` or `gnuplot figures.gp`",
                      profile_figures(series, title.str(), cross, r0), kProfileCanvas))
    return "figures not drawn (the reason is above)";
  std::string list = "figures:";
  for (const char* f : {"fig5a", "fig5b", "fig6"})
    if (fs::exists(dir / (std::string(f) + ".png")))
      list += std::string(" ") + (dir / f).string() + ".{png,pdf}";
  return list;
}

}  // namespace capsule::compare
