// capsule study coverage: whether the intervals of `capsule infer` on a square-pore database
// hold as often as they claim (issue 30 item 2). Runs of the database's own scene (model,
// membrane, level, wall) at random (a/ell, Ca) off its grid are the known answers; each is
// measured `draws` times with synthetic errors at the levels `infer` assumes by default
// (infer.hpp, assumed_error), fed to infer() as the paper's section 4.4 feeds it (L, a_app,
// v_O and mu), and the answer's a/ell, Ca and G_s are compared with the truth: the fraction
// inside one and two of its standard uncertainties, against 0.683 and 0.954 for calibrated
// Gaussian intervals. A run that the database would not chart (neither steady nor standing
// still in its folds, sweep.hpp charted_outcome) is no known answer and is left out. Draw 0 of
// each run is the truth itself with the same stated errors (not counted): the answer's own
// bias, that of the database's interpolation and mesh.
//
// Writes coverage.csv (one row per draw) and coverage_summary.csv; runs kept in the cache
// (finished ones reused, so that an interrupted study resumes, and `--cached` redraws).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "common/run/io.hpp"
#include "common/run/version.hpp"
#include "compare/cases/case_runs.hpp"
#include "compare/cases/jobs.hpp"
#include "compare/cases/results.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/figures/gnuplot.hpp"
#include "compare/inverse/coverage.hpp"
#include "compare/inverse/infer.hpp"
#include "compare/inverse/synthetic.hpp"
#include "compare/sweep/database.hpp"
#include "compare/sweep/sweep.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;
using namespace synthetic;

namespace {

// |answer - truth| in units of the answer's standard uncertainty.
double z_score(double answer, double error, double truth) {
  return error > 0.0 ? std::abs(answer - truth) / error : NAN;
}

// Whether the truth lies in the answer's 68 % (k = 1) or 95 % (k = 2) interval: the
// posterior's where infer gives one, else answer +- k errors (linear propagation).
bool covered(const std::array<double, 4>& interval, double answer, double error, double truth,
             int k) {
  if (std::isfinite(interval[0]))
    return k == 1 ? interval[0] <= truth && truth <= interval[1]
                  : interval[2] <= truth && truth <= interval[3];
  return z_score(answer, error, truth) <= k;
}

// How often one method's intervals held the truth, over the draws it answered ("ok").
struct Tally {
  int answered = 0, draws = 0;
  std::array<int, 3> within1{}, within2{};  // a/ell, Ca, G_s
  void add(const InferResult& r, const std::array<double, 3>& truth) {
    ++draws;
    if (r.status != "ok") return;
    ++answered;
    const std::array<const std::array<double, 4>*, 3> iv = {&r.a_interval, &r.ca_interval,
                                                            &r.shear_modulus_interval};
    const std::array<double, 3> answer = {r.a, r.ca, r.shear_modulus},
                                error = {r.a_error, r.ca_error, r.shear_modulus_error};
    for (int q = 0; q < 3; ++q) {
      within1[q] += covered(*iv[q], answer[q], error[q], truth[q], 1);
      within2[q] += covered(*iv[q], answer[q], error[q], truth[q], 2);
    }
  }
};

// One row of coverage.csv: the draw's answer against the truth.
std::string draw_row(const Point& p, int d, const InferResult& r, double gs) {
  std::ostringstream o;
  o << p.a << ',' << p.ca << ',' << d << ',' << r.status << ',' << cell(r.a) << ','
    << cell(r.a_error) << ',' << cell(r.ca) << ',' << cell(r.ca_error) << ',' << cell(gs) << ','
    << cell(r.shear_modulus) << ',' << cell(r.shear_modulus_error) << ','
    << cell(z_score(r.a, r.a_error, p.a)) << ',' << cell(z_score(r.ca, r.ca_error, p.ca)) << ','
    << cell(z_score(r.shear_modulus, r.shear_modulus_error, gs));
  for (const auto* iv : {&r.a_interval, &r.ca_interval, &r.shear_modulus_interval})
    o << ',' << cell((*iv)[0]) << ',' << cell((*iv)[1]);
  return o.str() + '\n';
}

const char* const kQuantities[] = {"size_ratio", "ca", "shear_modulus"};

// A CSV file as rows of fields (the header first); empty when it cannot be read.
std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(split_csv_line(line));
  return rows;
}

// Methods: the posterior, linear propagation, and the contour's posterior (a database with
// profiles only: methods = 3).
void summary(const std::array<Tally, 3>& t, int methods_used, const fs::path& out) {
  std::ostringstream o;
  o << "method,quantity,draws,answered,within_1_sigma,within_2_sigma\n";
  std::printf("%-20s %-14s %6s %9s %8s %8s\n", "intervals", "quantity", "draws", "answered",
              "1 sigma", "2 sigma");
  const char* methods[] = {"posterior", "linear propagation", "contour"};
  for (int m = 0; m < methods_used; ++m)
    for (int q = 0; q < 3; ++q) {
      const double f1 = double(t[m].within1[q]) / t[m].answered;
      const double f2 = double(t[m].within2[q]) / t[m].answered;
      o << methods[m] << ',' << kQuantities[q] << ',' << t[m].draws << ',' << t[m].answered << ','
        << cell(f1) << ',' << cell(f2) << '\n';
      std::printf("%-20s %-14s %6d %9d %8.3f %8.3f\n", methods[m], kQuantities[q], t[m].draws,
                  t[m].answered, f1, f2);
    }
  common::write_text_atomic(out / "coverage_summary.csv", o.str());
}

// coverage_contour.csv: the median 68 % widths of ln G_s from (L, a_app) and from the contour
// over the same draws, and their ratio.
void contour_widths(std::vector<double> lengths, std::vector<double> contour, const fs::path& out) {
  auto median = [](std::vector<double> v) {
    if (v.empty()) return double(NAN);
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double ml = median(lengths), mc = median(contour);
  fs::create_directories(out);
  common::write_text_atomic(out / "coverage_contour.csv",
                            "draws,median_width_lengths,median_width_contour,ratio\n" +
                                std::to_string(lengths.size()) + ',' + cell(ml) + ',' + cell(mc) +
                                ',' + cell(mc / ml) + '\n');
  std::printf(
      "G_s 68 %% width (ln) on %zu parachute draws: %.3f from L and a_app, %.3f from the "
      "contour (ratio %.2f)\n",
      lengths.size(), ml, mc, mc / ml);
}

}  // namespace

bool coverage_study(const std::string& program, const CoverageRuns& c, const fs::path& cache,
                    const fs::path& out) {
  DatabaseModel db(c.database);
  const common::Scene base = database_scene(c.database);
  const std::vector<Point> points = random_points(db, c.runs, c.seed);
  // The cache's record of what it holds (and its marker for --cache), written when runs may be
  // added; each run's own summary.json says which capsule made it.
  fs::create_directories(cache);
  if (!c.cached_only) {
    nlohmann::json j = {{"database", c.database.string()},
                        {"seed", c.seed},
                        {"scene", nlohmann::json::parse(common::scene_to_json(base))}};
    for (const Point& p : points) j["cases"].push_back({p.a, p.ca});
    common::write_text_atomic(cache / "coverage.json", j.dump(2) + "\n");
  }
  const std::vector<nlohmann::json> runs =
      run_points(program, base, points, cache, c.jobs, c.cached_only, "coverage");
  std::ostringstream o;
  o << "size_ratio,ca,draw,status,size_ratio_answer,size_ratio_error,ca_answer,ca_error,"
       "shear_modulus,shear_modulus_answer,shear_modulus_error,z_size_ratio,z_ca,"
       "z_shear_modulus,size_ratio_lo68,size_ratio_hi68,ca_lo68,ca_hi68,shear_modulus_lo68,"
       "shear_modulus_hi68\n";
  std::string header = o.str(), contour_rows;  // coverage_contour_draws.csv: the same columns
  std::array<Tally, 3> tally;  // the posterior's intervals, linear propagation's, the contour's
  Draws noise(c.seed + 1), contour_noise(c.seed + 2);
  // The 68 % widths of ln G_s, (L, a_app) against the contour, on the same draws of runs with
  // a parachute (a hollow rear deeper than a pixel).
  std::vector<double> width_lengths, width_contour;
  auto width = [](const InferResult& r) {
    return std::log(r.shear_modulus_interval[1] / r.shear_modulus_interval[0]);
  };
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Truth t = truth_of(runs[k], cache / run_name(points[k]));
    if (!t.steady) {
      o << points[k].a << ',' << points[k].ca << ",,not_charted" << std::string(16, ',') << '\n';
      continue;
    }
    const double gs = kViscosity * kMeanVelocity / points[k].ca;
    const std::array<double, 3> truth = {points[k].a, points[k].ca, gs};
    for (int d = 0; d <= c.draws; ++d) {
      const InferInput in = measure(t, noise, d > 0);
      const InferResult r = infer(db, in);
      o << draw_row(points[k], d, r, gs);
      const bool contour = db.has_profiles() && !t.profile.empty();
      // Draw 0 of the contour too: its points on the run's own profile, the interpolation's
      // bias against the intervals it claims.
      if (d == 0 && contour)
        contour_rows +=
            draw_row(points[k], d, infer(db, measure_contour(t, contour_noise, false)), gs);
      if (d == 0) continue;
      tally[0].add(r, truth);
      tally[1].add(infer(db, in, IntervalMethod::Linear), truth);
      if (!contour) continue;
      const InferResult rc = infer(db, measure_contour(t, contour_noise));
      contour_rows += draw_row(points[k], d, rc, gs);
      tally[2].add(rc, truth);
      if (r.status == "ok" && rc.status == "ok" && t.parachute > assumed_error::kLength)
        width_lengths.push_back(width(r)), width_contour.push_back(width(rc));
    }
  }
  if (db.has_profiles()) contour_widths(width_lengths, width_contour, out);
  fs::create_directories(out);
  common::write_text_atomic(out / "coverage.csv", o.str());
  if (db.has_profiles())
    common::write_text_atomic(out / "coverage_contour_draws.csv", header + contour_rows);
  summary(tally, db.has_profiles() ? 3 : 2, out);
  const bool plotted = render_figures(
      out, "coverage.gp", "# written by capsule study coverage; redraw with `gnuplot coverage.gp`",
      {{"coverage",
        {{"TITLE", "capsule infer against " + std::to_string(points.size()) +
                       " off-grid runs of its database (level " + std::to_string(base.mesh) + ", " +
                       std::string(common::name(base.membrane)) + " membrane)"}}}},
      kPairCanvas);
  std::printf("wrote %s, coverage_summary.csv%s\n", (out / "coverage.csv").string().c_str(),
              plotted ? " and coverage.{png,pdf}" : " (gnuplot failed)");
  return plotted;
}

std::string coverage_section(const fs::path& out, const std::string& command) {
  const std::vector<std::vector<std::string>> sum = csv_rows(out / "coverage_summary.csv");
  const std::vector<std::vector<std::string>> draws = csv_rows(out / "coverage.csv");
  std::ostringstream o;
  o << "## Intervals of `capsule infer` against off-grid runs\n\nMade by `" << command
    << "` (capsule " << common::version_string() << ").\n\n"
    << "Runs of the square-pore database's own scene at random (a/ell, Ca) inside its charted "
       "domain, each measured 20 times with the errors infer assumes (L 0.02 ell, a_app "
       "0.01 ell, v_O 1 %) and fed to infer as section 4.4 does (L, a_app, v_O, mu). The "
       "fraction of answered draws whose interval holds the run's own a/ell, Ca and G_s; "
       "calibrated intervals: 0.683 and 0.954.\n\n"
       "| intervals | quantity | answered / draws | in 68 % | in 95 % |\n|---|---|---|---|---|\n";
  const std::string figure = "\n![infer's answers against the runs' truth](coverage.png)\n";
  for (std::size_t k = 1; k < sum.size(); ++k) {
    const auto& r = sum[k];
    if (r.size() < 6) continue;
    char f[64];
    std::snprintf(f, sizeof f, "%.3f | %.3f", std::atof(r[4].c_str()), std::atof(r[5].c_str()));
    o << "| " << r[0] << " | " << r[1] << " | " << r[3] << " / " << r[2] << " | " << f << " |\n";
  }
  // Draw 0: the truth itself. Where it comes back outside its own 68 % interval the database
  // misses the run by more than its estimated error.
  int runs = 0, outside = 0, charted = 0;
  double worst = 0;
  for (std::size_t k = 1; k < draws.size(); ++k) {
    const auto& r = draws[k];  // a line's empty trailing fields are not split off
    if (r.size() < 4 || r[2] != "0") continue;
    ++runs;
    if (r[3] != "ok" || r.size() < 18) continue;
    ++charted;
    const double ca = std::atof(r[1].c_str()), answer = std::atof(r[6].c_str());
    worst = std::max(worst, std::abs(answer / ca - 1.0));
    if (!(std::atof(r[16].c_str()) <= ca && ca <= std::atof(r[17].c_str()))) ++outside;
  }
  char line[800];
  std::snprintf(line, sizeof line,
                "\nThe truth itself as input (no noise): %d of %d runs answered `ok`; %d of them "
                "return a Ca whose 68 %% interval misses the run's own, the largest relative "
                "error in Ca %.2f. Those are the database's own errors beyond its estimate (the "
                "leave-one-out error): a plain membrane folds where it is hoop-compressed, "
                "and where L barely changes with Ca (small a/ell and Ca) a small error in L "
                "moves Ca far.\n\n",
                charted, runs, outside, worst);
  std::string contour;
  const std::vector<std::vector<std::string>> w = csv_rows(out / "coverage_contour.csv");
  if (w.size() > 1 && w[1].size() >= 4)
    contour = "Contour (`infer --contour`, 40 points of one pixel each, with v_O): over the " +
              w[1][0] + " draws of runs with a parachute (L - L_a above a pixel) that both " +
              "answer, the median 68 % width of ln G_s is " + w[1][2] + " from the contour and " +
              w[1][1] + " from L and a_app (ratio " + w[1][3] + ").\n\n";
  return o.str() + line + contour + figure + "\n";
}

}  // namespace capsule::compare
