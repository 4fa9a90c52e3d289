// capsule study laws: whether `infer --compare-laws` names the membrane law that made a
// capsule (issue 30 item 4). For each database (one law each, same pore), runs of its own
// scene at random (a/ell, Ca) off its grid are capsules of a known law; each is measured
// `draws` times with the errors infer assumes, as a contour (40 points of one pixel, v_O) and
// as L, a_app and v_O, and fitted against every database. A draw is named right when the
// true law wins by ln Bayes factor >= kDistinguishable, wrong when another law does, and
// undecided below it. Beside the verdict: the G_s each law's fit returns, so that the cost
// of fitting with the wrong law is measured too.
//
// Writes laws.csv (one row per draw and input) and laws_summary.csv; runs kept in cache/<law>/
// (finished ones reused: an interrupted study resumes, and `--cached` redraws).

#include "compare/inverse/law_study.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "common/run/io.hpp"
#include "common/run/version.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/inverse/laws.hpp"
#include "compare/inverse/synthetic.hpp"
#include "compare/sweep/database.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;
using namespace synthetic;

namespace {

// Bands of Ca: below 0.02 the capsules barely deform and no law should be told apart.
const char* ca_band(double ca) {
  return ca < 0.02 ? "Ca < 0.02" : ca < 0.05 ? "0.02 <= Ca < 0.05" : "Ca >= 0.05";
}

std::string law_name(const common::Scene& s) {
  std::string n(common::name(s.law));
  if (s.law == common::LawKind::Skalak) n += " C=" + exact_number(s.skalak_c);
  return n + " " + std::string(common::name(s.membrane));
}

// Named right, wrong or undecided, per (input, true law, Ca band); and |ln G_s ratio| of the
// other laws' answers to the true law's.
struct Count {
  int draws = 0, right = 0, wrong = 0, undecided = 0;
  std::vector<double> gs_shift;
};
using Tally = std::map<std::array<std::string, 3>, Count>;

struct Databases {
  std::vector<std::unique_ptr<DatabaseModel>> models;
  std::vector<common::Scene> scenes;
  std::vector<std::string> names;
  std::vector<ForwardModel*> pointers() const {
    std::vector<ForwardModel*> p;
    for (const auto& m : models) p.push_back(m.get());
    return p;
  }
};

Databases open_databases(const std::vector<fs::path>& files) {
  Databases d;
  for (const fs::path& f : files) {
    d.scenes.push_back(database_scene(f));
    d.models.push_back(std::make_unique<DatabaseModel>(f));
    d.names.push_back(law_name(d.scenes.back()));
  }
  for (std::size_t k = 1; k < d.scenes.size(); ++k) {
    if (d.scenes[k].pore != d.scenes[0].pore)
      throw InputError("study", "--compare-laws: " + files[k].string() +
                                    " is not allowed; allowed: a database of the same pore as " +
                                    files[0].string());
    if (std::count(d.names.begin(), d.names.end(), d.names[k]) > 1)
      throw InputError("study", "--compare-laws: " + files[k].string() +
                                    " is not allowed; allowed: a database of another law than " +
                                    d.names[k]);
  }
  return d;
}

// One draw of one input against every law: its laws.csv row, counted into the tally.
std::string judge(const Databases& d, std::size_t truth, const Point& p, int draw,
                  const std::string& input, const InferInput& in, Tally& tally) {
  const LawComparison c = compare_laws(d.pointers(), d.names, in);
  const bool decided = c.best >= 0 && c.distinguishable;
  const std::string verdict = !decided ? "undecided" : c.best == int(truth) ? "right" : "wrong";
  Count& n = tally[{input, d.names[truth], ca_band(p.ca)}];
  ++n.draws;
  ++(verdict == "right" ? n.right : verdict == "wrong" ? n.wrong : n.undecided);
  const double gs_true = c.fits[truth].result.shear_modulus;
  std::ostringstream o;
  o << d.names[truth] << ',' << p.a << ',' << p.ca << ',' << draw << ',' << input << ',' << verdict
    << ',' << (c.best >= 0 ? d.names[c.best] : "") << ',' << cell(c.log_bayes) << ','
    << cell(kViscosity * kMeanVelocity / p.ca);
  for (std::size_t k = 0; k < d.names.size(); ++k) {
    const double gs = c.fits[k].result.shear_modulus;
    o << ',' << cell(gs);
    if (k != truth && std::isfinite(gs) && std::isfinite(gs_true))
      n.gs_shift.push_back(std::abs(std::log(gs / gs_true)));
  }
  return o.str() + '\n';
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void write_summary(const Tally& tally, const fs::path& out) {
  std::ostringstream o;
  o << "input,true_law,ca_band,draws,right,wrong,undecided,median_gs_shift\n";
  std::printf("%-8s %-28s %-18s %6s %6s %6s %9s %9s\n", "input", "true law", "Ca", "draws", "right",
              "wrong", "undecided", "G_s shift");
  for (const auto& [key, n] : tally) {
    const double shift = std::expm1(median(n.gs_shift));
    o << key[0] << ',' << key[1] << ',' << key[2] << ',' << n.draws << ',' << n.right << ','
      << n.wrong << ',' << n.undecided << ',' << cell(shift) << '\n';
    std::printf("%-8s %-28s %-18s %6d %6d %6d %9d %8.1f%%\n", key[0].c_str(), key[1].c_str(),
                key[2].c_str(), n.draws, n.right, n.wrong, n.undecided, 100 * shift);
  }
  common::write_text_atomic(out / "laws_summary.csv", o.str());
}

}  // namespace

bool law_study(const std::string& program, const LawStudyRuns& r, const fs::path& cache,
               const fs::path& out) {
  const Databases d = open_databases(r.databases);
  std::ostringstream rows;
  rows << "true_law,size_ratio,ca,draw,input,verdict,named_law,log_bayes,shear_modulus";
  for (const std::string& n : d.names) rows << ",shear_modulus_" << n;
  rows << '\n';
  Tally tally;
  Draws noise(r.seed + 1);
  // The cache's marker, written only when runs may be added (a --cached redraw writes nothing
  // into it, as the coverage study's).
  if (!r.cached_only) {
    fs::create_directories(cache);
    common::write_text_atomic(cache / "laws.json",
                              "{\"databases\": " + std::to_string(r.databases.size()) +
                                  ", \"seed\": " + std::to_string(r.seed) + "}\n");
  }
  for (std::size_t k = 0; k < d.models.size(); ++k) {
    const std::vector<Point> points = random_points(*d.models[k], r.runs, r.seed + 7 * unsigned(k));
    const fs::path dir = cache / ("law" + std::to_string(k));
    const std::vector<nlohmann::json> runs =
        run_points(program, d.scenes[k], points, dir, r.jobs, r.cached_only, "laws");
    for (std::size_t p = 0; p < points.size(); ++p) {
      const Truth t = truth_of(runs[p], dir / run_name(points[p]));
      if (!t.steady) continue;
      for (int draw = 1; draw <= r.draws; ++draw) {
        if (d.models[0]->has_profiles() && !t.profile.empty())
          rows << judge(d, k, points[p], draw, "contour", measure_contour(t, noise), tally);
        rows << judge(d, k, points[p], draw, "lengths", measure(t, noise, true), tally);
      }
    }
  }
  fs::create_directories(out);
  common::write_text_atomic(out / "laws.csv", rows.str());
  write_summary(tally, out);
  std::printf("wrote %s and laws_summary.csv\n", (out / "laws.csv").string().c_str());
  return true;
}

std::string law_section(const fs::path& out, const std::string& command) {
  std::ifstream in(out / "laws_summary.csv");
  std::ostringstream o;
  o << "## Telling membrane laws apart\n\nMade by `" << command << "` (capsule "
    << common::version_string() << ").\n\n"
    << "Runs of each database's own scene at random (a/ell, Ca) inside its charted domain are "
       "capsules of a known law; each is measured 10 times with the errors infer assumes, as "
       "a contour (40 points of one pixel, with v_O) and as L, a_app and v_O, and fitted "
       "against every database (`infer --compare-laws`). Right: the true law wins by ln "
       "Bayes factor >= 3; wrong: another law does; undecided: neither. G_s shift: the "
       "median |G_s(other law) / G_s(true law) - 1| of the same draws, what fitting with the "
       "wrong law costs.\n\n"
       "| input | true law | Ca | draws | right | wrong | undecided | G_s shift |\n"
       "|---|---|---|---|---|---|---|---|\n";
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() < 8) continue;
    char shift[32];
    std::snprintf(shift, sizeof shift, "%.1f %%", 100 * std::atof(f[7].c_str()));
    o << "| " << f[0] << " | " << f[1] << " | " << f[2] << " | " << f[3] << " | " << f[4] << " | "
      << f[5] << " | " << f[6] << " | " << shift << " |\n";
  }
  return o.str() + "\n";
}

}  // namespace capsule::compare
