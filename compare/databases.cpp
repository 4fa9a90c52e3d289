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

#include "common/io.hpp"
#include "compare/cli.hpp"
#include "compare/commands.hpp"
#include "compare/database.hpp"
#include "compare/figures.hpp"
#include "compare/gnuplot.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kColumns = {"length", "axial_length", "parachute_depth",
                                           "apparent_size_ratio", "velocity"};

// A parachute: the rear dimple at least this deep (in ell). The yz profile of a slug has
// L = L_a up to the profile's interpolation, far below it.
constexpr double kParachuteDepth = 0.01;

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
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v), ++n; }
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
    if (const auto l = at_ca(ci, "length", ca)) length.add(sq.value.at("length")[i] / *l);
    if (const auto d = at_ca(ci, "parachute_depth", ca))
      depth.add(sq.value.at("parachute_depth")[i] - *d);
    const std::vector<double>& l = sq.value.at("length");
    if (i >= std::size_t(std::min_element(l.begin(), l.end()) - l.begin()))
      if (const auto c = ca_for_length(ci, l[i])) same_l.add(100 * (ca / *c - 1));
  }
  return {
      {"4.3", "Ca in the square pore must be about 60 % higher for the same L",
       "Ca_square / Ca_circle - 1 = " + same_l.text("%+.0f %%"), std::nullopt},
      {"4.3", "v_O is 10 % higher in the square than in the circular pore (same Ca)",
       "v_square / v_circle = " + velocity.text("%.3f"), std::nullopt},
      {"fig. 11", "for the same Ca the capsule is more deformed in the cylindrical pore",
       "L_square / L_circle = " + length.text("%.3f"), length.n > 0 && length.hi < 1},
      {"4.3", "L - L_a is the same for the two pores (same Ca)",
       "(L - L_a)_square - (L - L_a)_circle = " + depth.text("%+.3f") + " ell", std::nullopt},
  };
}

// Section 4.3 and figure 12: the square database over all its a/ell.
std::vector<Statement> square_statements(const Database& sq, const Database& ci) {
  std::string compressed, parachute_all, slug_from, ca_max;
  double last_all = -1, first_slug = INFINITY;
  Range under;
  for (const DatabaseSeries& s : sq.series) {
    const std::vector<double>& l = s.value.at("length");
    const std::vector<double>& d = s.value.at("parachute_depth");
    for (double a_app : s.value.at("apparent_size_ratio")) under.add(a_app / s.a);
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
      const auto c =
          std::find_if(d.begin(), d.end(), [](double v) { return v >= kParachuteDepth; });
      char b[80];
      std::snprintf(b, sizeof b, "%s%g: %s", slug_from.empty() ? "" : ", ", s.a,
                    c == d.end() ? "none charted"
                                 : ("Ca_c in (" + exact_number(s.ca[c - d.begin() - 1]) + ", " +
                                    exact_number(s.ca[c - d.begin()]) + "]")
                                       .c_str());
      slug_from += b;
    }
    const DatabaseSeries* c = series_at(ci, s.a);
    char b[80];
    std::snprintf(b, sizeof b, "%s%g: %g vs %s", ca_max.empty() ? "" : ", ", s.a, s.ca.back(),
                  c ? exact_number(c->ca.back()).c_str() : "-");
    ca_max += b;
  }
  char all_text[160];
  std::snprintf(all_text, sizeof all_text,
                "parachute (L - L_a >= %g ell) at every charted Ca up to a/ell = %g; a slug at "
                "some Ca from a/ell = %g",
                kParachuteDepth, last_all, first_slug);
  return {
      {"4.3", "a/ell < 1: L first decreases with Ca (axial compression, Ca <= 0.02)",
       "Ca of the shortest L, per a/ell: " + compressed, std::nullopt},
      {"4.3", "parachute for all Ca when a/ell <= 0.95-0.97", all_text,
       last_all >= 0.95 && first_slug <= 1.0},
      {"4.3", "a/ell >= 1: parachute only above a critical Ca_c", "per a/ell: " + slug_from,
       std::nullopt},
      {"4.3, fig. 12(c)", "a_app always underestimates a", "a_app / a = " + under.text("%.4f"),
       under.n > 0 && under.hi < 1},
      {"4.2", "Ca_max is larger in the square than in the circular pore",
       "last charted Ca, square vs circle, per a/ell: " + ca_max, std::nullopt},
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

int databases_command(const fs::path& square_file, const fs::path& circle_file, double a,
                      const fs::path& out) {
  Database sq, ci;
  try {
    sq = read_database(square_file, kColumns);
    ci = read_database(circle_file, kColumns);
  } catch (const std::exception& e) {
    return input_error("compare", std::string("--databases: ") + e.what() +
                                      " is not allowed; allowed: two database.csv of capsule "
                                      "sweep, square then circle");
  }
  if (sq.pore != "square" || ci.pore != "circle")
    return input_error("compare", "--databases: pores " + sq.pore + "," + ci.pore +
                                      " are not allowed; allowed: a square-pore database, "
                                      "then a circular-pore one");
  const DatabaseSeries* s = series_at(sq, a);
  const DatabaseSeries* c = series_at(ci, a);
  if (!s || !c || s->ca.size() < 2 || c->ca.size() < 2)
    return input_error("compare", "--size-ratio: " + exact_number(a) +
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
      "%s%s\nwrote %s\n", md.str().c_str(),
      drawn ? "figures: fig11.{png,pdf}, fig12.{png,pdf}" : "figures: not drawn (see above)",
      out.string().c_str());
  return 0;
}

}  // namespace capsule::compare
