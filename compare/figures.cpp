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

std::string figure_script(const std::vector<Series>& series, const std::string& title,
                          bool cross_section, double r0) {
  const nlohmann::json& ref = series.front().summary;
  const std::string u = length_unit(ref);
  const bool pore = ref.value("scene", "pore") == "pore";
  const nlohmann::json metrics = ref.value("metrics", nlohmann::json::object());
  auto plot_list = [&](const std::string& file, const std::string& x, const std::string& y,
                       bool mirror, const std::string& suffix, bool dashed = false) {
    std::ostringstream p;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const Series& s = series[k];
      const std::string style =
          s.lines ? (dashed ? "with lines lw 2 dt 2" : "with lines lw 2")
                  : (dashed ? "with points pt 6 ps 0.6" : "with points pt 7 ps 0.45");
      p << (k ? ", \\\n     " : "") << "'" << s.folder << "/" << file << "' skip 1 using " << x
        << ":" << y << " " << style << " lc rgb '" << s.colour << "' title '" << s.label << suffix
        << "'";
      if (mirror)
        p << ", \\\n     '" << s.folder << "/" << file << "' skip 1 using " << x << ":(-$" << y
          << ") " << style << " lc rgb '" << s.colour << "' notitle";
    }
    return p.str();
  };
  std::ostringstream body5a, body5b, body6;
  body5a << "set title '" << title << ": profiles in the yz-plane"
         << (pore ? " (grey: compression, tau_2 < 0, axisymmetric)" : "") << "'\n"
         << "set xlabel 'z / " << u << "'\nset ylabel 'y / " << u << "'\nset size ratio -1\n"
         << "set key outside right top\n"
         << shading(metrics.value("compression_z", nlohmann::json::array()));
  if (pore)
    body5a << "set yrange [-1.15:1.15]\nset arrow 100 from graph 0, first 1 to graph 1, first 1 "
              "nohead lw 3 lc rgb 'black'\nset arrow 101 from graph 0, first -1 to graph 1, "
              "first -1 nohead lw 3 lc rgb 'black'\n";
  body5a << "plot " << plot_list("profile.csv", "3", "2", true, "") << "\n";
  if (cross_section) {
    body5b << "set title '" << title << ": cross-profiles at z = 0'\n"
           << "set xlabel 'x / " << u << "'\nset ylabel 'y / " << u << "'\nset size ratio -1\n"
           << "set key outside right top\nplot ";
    bool first = true;
    for (const Series& s : series)
      if (!s.lines) {
        body5b << (first ? "" : ", ") << "'" << s.folder << "/cross_section.csv' skip 1 using 1:2 "
               << "with points pt 7 ps 0.45 lc rgb '" << s.colour << "' title '" << s.label << "'";
        first = false;
      }
    if (std::isfinite(r0))
      body5b << ", \\\n     'fig5b_circles.csv' skip 1 using 1:2 with lines lw 2 lc rgb '"
             << series.front().colour << "' title 'axisymmetric radius "
             << std::round(r0 * 1e4) / 1e4 << "'";
    if (pore && ref.value("pore", "circle") == "circle")
      body5b << ", \\\n     'fig5b_circles.csv' skip 1 using 3:4 with lines lw 3 lc rgb 'black' "
                "title 'wall'";
    body5b << "\n";
  }
  body6 << "set title '" << title << ": tensions along the yz profile'\n"
        << "set xlabel '{/Symbol q} / {/Symbol p}'\nset ylabel 'tension / G_s'\nset size noratio\n"
        << "set xrange [0:1]\nset key outside right top\nset xzeroaxis lt 1 lc rgb 'gray40'\n"
        << shading(metrics.value("compression_theta", nlohmann::json::array())) << "plot "
        << plot_list("profile.csv", "1", "4", false, ", {/Symbol t}_1") << ", \\\n     "
        << plot_list("profile.csv", "1", "5", false, ", {/Symbol t}_2", true) << "\n";
  // Each figure twice: PNG for the README and screens, PDF for papers.
  std::ostringstream g;
  g << "# written by capsule; redraw with `capsule plot .` or `gnuplot figures.gp`\n"
    << "set datafile separator ','\nset encoding utf8\n";
  const std::vector<std::pair<std::string, std::string>> figs = {
      {"fig5a", body5a.str()}, {"fig5b", body5b.str()}, {"fig6", body6.str()}};
  for (const auto& [name, body] : figs) {
    if (body.empty()) continue;
    for (const auto& [term, ext] :
         {std::pair{"pngcairo size 1100,560 enhanced font 'Sans,12'", "png"},
          std::pair{"pdfcairo size 7.5in,3.8in enhanced font 'Sans,10'", "pdf"}})
      g << "reset\nset datafile separator ','\nset terminal " << term << "\nset output '" << name
        << "." << ext << "'\n"
        << body << "unset output\n";
  }
  return g.str();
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

bool run_gnuplot(const fs::path& dir, const std::string& name, const std::string& script) {
  common::write_text_atomic(dir / name, script);
  const std::string cmd =
      "cd '" + dir.string() + "' && gnuplot '" + name + "' > '" + name + ".log' 2>&1";
  return std::system(cmd.c_str()) == 0;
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
  if (!run_gnuplot(dir, "figures.gp", figure_script(series, title.str(), cross, r0)))
    return "gnuplot failed (is gnuplot-nox installed?): see " + (dir / "figures.gp.log").string();
  std::string list = "figures:";
  for (const char* f : {"fig5a", "fig5b", "fig6"})
    if (fs::exists(dir / (std::string(f) + ".png")))
      list += std::string(" ") + (dir / f).string() + ".{png,pdf}";
  return list;
}

}  // namespace capsule::compare
