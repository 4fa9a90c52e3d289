// capsule compare --databases SQUARE,CIRCLE: the paper's figures 11 and 12 drawn from two
// sweep databases (square and circular pore), and its statements of sections 4.1-4.3 set
// beside the numbers the databases give (databases.json, statements.md; issue 12).
//
// Layout of OUT:
//   fig11_square.csv, fig11_circle.csv   L, L_a, v_O over Ca at one a/ell (figure 11)
//   fig12.csv                           every a/ell of the square database (figure 12)
//   fig11.{png,pdf}, fig12.{png,pdf}    and the gnuplot scripts that drew them
//   databases.json, statements.md       the statements and our numbers

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/run/io.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/figures/figures.hpp"
#include "compare/figures/gnuplot.hpp"
#include "compare/inverse/databases.hpp"
#include "compare/inverse/infer.hpp"
#include "compare/sweep/database.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kColumns = {"length", "axial_length", "parachute_depth",
                                           "apparent_size_ratio", "velocity"};

// A parachute: the rear dimple at least this deep (in ell). The yz profile of a slug has
// L = L_a up to the profile's interpolation, far below it.
constexpr double kParachuteDepth = 0.01;
// The yz profile's volume is exact to about 1e-5 relative for a round capsule, so a_app
// below a is asked to that accuracy.
constexpr double kProfileAccuracy = 1e-4;

const DatabaseSeries* series_at(const Database& d, double a) {
  for (const DatabaseSeries& s : d.series)
    if (s.a == a) return &s;
  return nullptr;
}

std::optional<double> at_ca(const DatabaseSeries& s, const std::string& column, double ca) {
  return interp1(s.ca, s.value.at(column), ca);
}

// The Ca at which L reaches `length` on the rising part of the series (L first falls at
// small Ca when a/ell < 1, section 4.3); nullopt outside it.
std::optional<double> ca_for_length(const DatabaseSeries& s, double length) {
  const std::vector<double>& l = s.value.at("length");
  const std::size_t lowest = std::min_element(l.begin(), l.end()) - l.begin();
  if (length < l[lowest] || length > l.back()) return std::nullopt;
  double lo = s.ca[lowest], hi = s.ca.back();
  for (int k = 0; k < 60; ++k) {  // bisection on the monotone interpolant
    const double mid = 0.5 * (lo + hi);
    (*at_ca(s, "length", mid) < length ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  int n = 0;
  std::vector<std::pair<double, double>> points;  // (where, value), for the per-point text
  void add(double v, double where = NAN) {
    lo = std::min(lo, v), hi = std::max(hi, v), ++n;
    points.push_back({where, v});
  }
  int above(double bound) const {
    return int(std::count_if(points.begin(), points.end(),
                             [bound](const auto& p) { return p.second >= bound; }));
  }
  // "where: value" for every point, e.g. "1.74: +200 %, 1.77: +150 %".
  std::string each(const char* format) const {
    std::string out;
    for (const auto& [where, v] : points) {
      char buf[64];
      std::snprintf(buf, sizeof buf, ("%s%.3g: " + std::string(format)).c_str(),
                    out.empty() ? "" : ", ", where, v);
      out += buf;
    }
    return out;
  }
  std::string text(const char* format) const {
    if (n == 0) return "no common points";
    char buf[96];
    std::string f = std::string(format) + " to " + format + " (%d points)";
    std::snprintf(buf, sizeof buf, f.c_str(), lo, hi, n);
    return buf;
  }
};

struct Statement {
  std::string where, paper, ours;
  std::optional<bool> holds;  // nullopt: a number to compare by eye, not a yes or no
};

// Section 4.3 and figure 11: the two pores at one a/ell, compared at the same Ca (the
// square's Ca points inside the circle's range) and at the same L.
std::vector<Statement> same_ratio_statements(const DatabaseSeries& sq, const DatabaseSeries& ci) {
  Range same_l, velocity, length, depth;
  for (std::size_t i = 0; i < sq.ca.size(); ++i) {
    const double ca = sq.ca[i];
    if (const auto v = at_ca(ci, "velocity", ca)) velocity.add(sq.value.at("velocity")[i] / *v);
    if (const auto l = at_ca(ci, "length", ca)) length.add(sq.value.at("length")[i] / *l, ca);
    if (const auto d = at_ca(ci, "parachute_depth", ca))
      depth.add(sq.value.at("parachute_depth")[i] - *d);
    const std::vector<double>& l = sq.value.at("length");
    if (i >= std::size_t(std::min_element(l.begin(), l.end()) - l.begin()))
      if (const auto c = ca_for_length(ci, l[i])) same_l.add(100 * (ca / *c - 1), l[i]);
  }
  return {
      {"4.3", "Ca in the square pore must be about 60 % higher for the same L",
       "Ca_square / Ca_circle - 1 at L/ell " + same_l.each("%+.0f %%"), std::nullopt},
      {"4.3", "v_O is 10 % higher in the square than in the circular pore (same Ca)",
       "v_square / v_circle = " + velocity.text("%.3f"), std::nullopt},
      {"fig. 11", "for the same Ca the capsule is more deformed in the cylindrical pore",
       "L_square / L_circle = " + length.text("%.3f") + "; at or above 1 at Ca " +
           [&] {
             std::string at;
             for (const auto& [ca, r] : length.points)
               if (r >= 1) at += (at.empty() ? "" : ", ") + exact_number(ca);
             return at.empty() ? std::string("none") : at;
           }(),
       length.n > 0 && length.hi < 1},
      {"4.3", "L - L_a is the same for the two pores (same Ca)",
       "(L - L_a)_square - (L - L_a)_circle = " + depth.text("%+.3f") + " ell", std::nullopt},
  };
}

double grid_end(const Database& d) {
  double end = 0;
  for (const DatabaseSeries& s : d.series) end = std::max(end, s.ca.back());
  return end;
}

// Section 4.3 and figure 12: the square database over all its a/ell.
std::vector<Statement> square_statements(const Database& sq, const Database& ci) {
  std::string compressed, parachute_all, slug_from, ca_max;
  double last_all = -1, first_slug = INFINITY;
  Range under;
  for (const DatabaseSeries& s : sq.series) {
    const std::vector<double>& l = s.value.at("length");
    const std::vector<double>& d = s.value.at("parachute_depth");
    for (std::size_t i = 0; i < s.ca.size(); ++i)
      under.add(s.value.at("apparent_size_ratio")[i] / s.a, s.ca[i]);
    if (s.a < 1) {
      const std::size_t lowest = std::min_element(l.begin(), l.end()) - l.begin();
      char b[64];
      std::snprintf(b, sizeof b, "%s%g: %g", compressed.empty() ? "" : ", ", s.a, s.ca[lowest]);
      compressed += b;
    }
    const bool all = std::all_of(d.begin(), d.end(), [](double v) { return v >= kParachuteDepth; });
    if (all && first_slug == INFINITY) last_all = s.a;
    if (!all) {
      first_slug = std::min(first_slug, s.a);
      // Ca_c: above the last slug every charted Ca has a parachute.
      const std::size_t last_slug =
          d.size() - 1 -
          (std::find_if(d.rbegin(), d.rend(), [](double v) { return v < kParachuteDepth; }) -
           d.rbegin());
      char b[96];
      std::snprintf(b, sizeof b, "%s%g: %s", slug_from.empty() ? "" : ", ", s.a,
                    last_slug + 1 == d.size() ? "no parachute above the last slug"
                                              : ("Ca_c in (" + exact_number(s.ca[last_slug]) +
                                                 ", " + exact_number(s.ca[last_slug + 1]) + "]")
                                                    .c_str());
      slug_from += b;
    }
    const DatabaseSeries* c = series_at(ci, s.a);
    char b[80];
    std::snprintf(b, sizeof b, "%s%g: %g vs %s", ca_max.empty() ? "" : ", ", s.a, s.ca.back(),
                  c ? exact_number(c->ca.back()).c_str() : "-");
    ca_max += b;
  }
  // A database that charts no slug (a sweep still short of a/ell 1) bounds the statement
  // from below only.
  const bool slug = std::isfinite(first_slug);
  char all_text[200];
  std::snprintf(all_text, sizeof all_text,
                "parachute (L - L_a >= %g ell) at every charted Ca up to a/ell = %g; %s",
                kParachuteDepth, last_all,
                slug ? ("a slug at some Ca from a/ell = " + exact_number(first_slug)).c_str()
                     : "no slug charted (its last a/ell)");
  if (slug_from.empty()) slug_from = "no slug charted";
  return {
      {"4.3", "a/ell < 1: L first decreases with Ca (axial compression, Ca <= 0.02)",
       "Ca of the shortest L, per a/ell: " + compressed, std::nullopt},
      {"4.3", "parachute for all Ca when a/ell <= 0.95-0.97", all_text,
       slug ? std::optional<bool>(last_all >= 0.95 && first_slug <= 1.0) : std::nullopt},
      {"4.3", "a/ell >= 1: parachute only above a critical Ca_c", "per a/ell: " + slug_from,
       std::nullopt},
      {"4.3, fig. 12(c)", "a_app always underestimates a",
       "a_app / a = " + under.text("%.5f") + "; " + std::to_string(under.above(1.0)) +
           " point(s) at or above 1 (by less than " + exact_number(kProfileAccuracy) +
           ": a nearly round capsule, equal to the profile's accuracy)",
       under.n > 0 && under.hi < 1 + kProfileAccuracy},
      {"4.2", "Ca_max is larger in the square than in the circular pore",
       "last charted Ca, square vs circle, per a/ell: " + ca_max +
           " (a row may end at its grid's last Ca: " + exact_number(grid_end(sq)) + " and " +
           exact_number(grid_end(ci)) + ")",
       std::nullopt},
  };
}

void write_series(const fs::path& file, const DatabaseSeries& s) {
  std::ofstream f(file);
  f << "ca,length,axial_length,velocity\n";
  for (std::size_t i = 0; i < s.ca.size(); ++i)
    f << exact_number(s.ca[i]) << ',' << exact_number(s.value.at("length")[i]) << ','
      << exact_number(s.value.at("axial_length")[i]) << ','
      << exact_number(s.value.at("velocity")[i]) << '\n';
}

// One gnuplot data block per a/ell (two blank lines apart: `index` in gnuplot).
std::string write_fig12(const fs::path& file, const Database& sq) {
  std::ofstream f(file);
  std::string ratios;
  f << "# size_ratio,ca,length,parachute_depth,apparent_minus_actual,velocity\n";
  for (const DatabaseSeries& s : sq.series) {
    ratios += (ratios.empty() ? "" : " ") + exact_number(s.a);
    for (std::size_t i = 0; i < s.ca.size(); ++i)
      f << exact_number(s.a) << ',' << exact_number(s.ca[i]) << ','
        << exact_number(s.value.at("length")[i]) << ','
        << exact_number(s.value.at("parachute_depth")[i]) << ','
        << exact_number(s.value.at("apparent_size_ratio")[i] - s.a) << ','
        << exact_number(s.value.at("velocity")[i]) << '\n';
    f << "\n\n";
  }
  return ratios;
}

std::string describe(const Database& d) {
  return d.model + " level " + std::to_string(d.mesh_level) + ", " + d.membrane + " membrane";
}

}  // namespace

bool databases_command(const fs::path& square_file, const fs::path& circle_file, double a,
                       const fs::path& out) {
  Database sq, ci;
  try {
    sq = read_database(square_file, kColumns);
    ci = read_database(circle_file, kColumns);
  } catch (const std::exception& e) {
    throw InputError("compare", std::string("--databases: ") + e.what() +
                                    "; allowed: two database.csv of capsule sweep, square "
                                    "then circle (each one scene, a row per case, finite "
                                    "values)");
  }
  if (sq.pore != "square" || ci.pore != "circle")
    throw InputError("compare", "--databases: pores " + sq.pore + "," + ci.pore +
                                    " are not allowed; allowed: a square-pore database, "
                                    "then a circular-pore one");
  const DatabaseSeries* s = series_at(sq, a);
  const DatabaseSeries* c = series_at(ci, a);
  if (!s || !c || s->ca.size() < 2 || c->ca.size() < 2)
    throw InputError("compare", "--size-ratio: " + exact_number(a) +
                                    " is not allowed; allowed: an a/ell charted at two Ca or "
                                    "more in both databases");
  fs::create_directories(out);
  write_series(out / "fig11_square.csv", *s);
  write_series(out / "fig11_circle.csv", *c);
  const std::string ratios = write_fig12(out / "fig12.csv", sq);

  std::vector<Statement> st = same_ratio_statements(*s, *c);
  const std::vector<Statement> more = square_statements(sq, ci);
  st.insert(st.end(), more.begin(), more.end());
  nlohmann::json j = {{"size_ratio", a},
                      {"square", {{"database", square_file.string()}, {"model", describe(sq)}}},
                      {"circle", {{"database", circle_file.string()}, {"model", describe(ci)}}},
                      {"parachute_depth_threshold", kParachuteDepth},
                      {"statements", nlohmann::json::array()}};
  std::ostringstream md;
  md << "| section | the paper | ours (a/ell = " << exact_number(a)
     << " for the first four) | holds |\n"
     << "|---|---|---|---|\n";
  for (const Statement& t : st) {
    j["statements"].push_back({{"section", t.where},
                               {"paper", t.paper},
                               {"ours", t.ours},
                               {"holds", t.holds ? nlohmann::json(*t.holds) : nlohmann::json()}});
    md << "| " << t.where << " | " << t.paper << " | " << t.ours << " | "
       << (t.holds ? (*t.holds ? "yes" : "no") : "-") << " |\n";
  }
  // How dense the square grid is: each point predicted without itself (along Ca) and
  // without its a/ell; a quarter of that is the error at the grid's own spacing (infer.hpp).
  const DatabaseModel model(square_file);
  const MetricVector loo = model.interpolation_error();
  j["square"]["leave_one_out_error"] = {{"length", loo[kLength]},
                                        {"apparent_size_ratio", loo[kApparentSize]},
                                        {"axial_length", loo[kAxialLength]},
                                        {"velocity", loo[kVelocityRatio]}};
  common::write_text_atomic(out / "databases.json", j.dump(2) + "\n");
  common::write_text_atomic(out / "statements.md", md.str());

  const std::string title_11 = "a / ell = " + exact_number(a) + ": square pore (" + describe(sq) +
                               ") and circular pore (" + describe(ci) + ")";
  const bool drawn =
      render_figures(out, "fig11_figure.gp",
                     "# written by capsule compare --databases; redraw with `gnuplot "
                     "fig11_figure.gp`",
                     {{"fig11", {{"TITLE", title_11}}}}, kPairCanvas) &&
      render_figures(out, "fig12_figure.gp",
                     "# written by capsule compare --databases; redraw with `gnuplot "
                     "fig12_figure.gp`",
                     {{"fig12", {{"TITLE", "square pore, " + describe(sq)}, {"RATIOS", ratios}}}},
                     kGridCanvas);
  std::printf(
      "square database, largest leave-one-out error (a quarter of it at the grid's spacing): "
      "L %.4f, a_app %.4f, L_a %.4f, v_O/V %.4f\n",
      loo[kLength], loo[kApparentSize], loo[kAxialLength], loo[kVelocityRatio]);
  std::printf(
      "%s%s\nwrote %s\n", md.str().c_str(),
      drawn ? "figures: fig11.{png,pdf}, fig12.{png,pdf}" : "figures: not drawn (see above)",
      out.string().c_str());
  return true;
}

}  // namespace capsule::compare
