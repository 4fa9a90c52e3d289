#include "compare/inverse/synthetic.hpp"

#include <cstdio>
#include <fstream>
#include <functional>

#include "compare/cases/case_runs.hpp"
#include "compare/cases/jobs.hpp"
#include "compare/cases/results.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/inverse/contour.hpp"
#include "compare/sweep/sweep.hpp"

namespace capsule::compare::synthetic {

namespace fs = std::filesystem;

// The database's scene, from its first row: every column `capsule sweep` writes that changes
// the result (t_end is the sweep's, 30).
common::Scene database_scene(const fs::path& file) {
  std::ifstream in(file);
  std::string header, first;
  std::getline(in, header), std::getline(in, first);
  const std::vector<std::string> names = split_csv_line(header), f = split_csv_line(first);
  auto value = [&](const std::string& name) {
    for (std::size_t k = 0; k < names.size() && k < f.size(); ++k)
      if (names[k] == name) return f[k];
    throw InputError("study", "--database: " + file.string() + " has no column " + name +
                                  "; allowed: a database.csv of capsule sweep");
  };
  const auto model = common::parse_model(value("model"));
  const auto pore = common::parse_pore(value("pore"));
  const auto membrane = common::parse_membrane(value("membrane"));
  const auto law = common::parse_law(value("law"));
  if (!model || !pore || !membrane || !law)
    throw InputError(
        "study", "--database: " + file.string() + " names an unknown model, pore, membrane or law");
  common::Scene s;
  s.model = *model, s.pore = *pore, s.membrane = *membrane, s.law = *law;
  s.skalak_c = std::atof(value("skalak_c").c_str());
  s.mesh = std::atoi(value("mesh_level").c_str());
  s.steady_solve = value("steady_solve") == "1";
  s.t_end = 30.0;
  s.quiet = true;
  return s;
}

// `runs` points drawn uniformly in a/ell and in log Ca over the database's domain, kept where
// its interpolant answers (inside the charted rows: Ca up to each a/ell's last steady one),
// rounded to 3 digits (the run's folder name and input).
std::vector<Point> random_points(DatabaseModel& db, int runs, std::uint32_t seed) {
  const std::array<double, 4> d = db.domain();  // a_lo, a_hi, ca_lo, ca_hi
  Draws r(seed);
  std::vector<Point> p;
  while (int(p.size()) < runs) {
    const double a = std::round(1e3 * (d[0] + (d[1] - d[0]) * r.uniform())) / 1e3;
    const double lc = std::log(d[2]) + (std::log(d[3]) - std::log(d[2])) * r.uniform();
    char ca_text[32];
    std::snprintf(ca_text, sizeof ca_text, "%.3g", std::exp(lc));
    const double ca = std::stod(ca_text);
    if (db.at(a, ca)) p.push_back({a, ca});
  }
  return p;
}

std::string run_name(const Point& p) {
  return "a" + exact_number(p.a) + "_ca" + exact_number(p.ca);
}

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

Truth truth_of(const nlohmann::json& s, const fs::path& dir) {
  Truth t;
  if (!s.is_object() || !charted_outcome(s.value("outcome", ""), metric_drift(dir))) return t;
  const nlohmann::json m = s.value("metrics", nlohmann::json::object());
  t.steady = true;
  t.length = json_number(m, "length"), t.apparent = json_number(m, "apparent_size_ratio");
  t.velocity_ratio = json_number(m, "velocity");
  t.parachute = t.length - json_number(m, "axial_length");
  t.profile = profile_samples(read_profile_csv(dir / "profile.csv"));
  return t;
}

// A contour drawn from the truth's profile: kContourPoints points evenly along the edge, the
// capsule anywhere within one ell of the image's origin, each coordinate off by a pixel (the
// error infer assumes, assumed_error::kLength), with v_O and mu as in measure().
InferInput measure_contour(const Truth& t, Draws& r, bool noise) {
  InferInput in;
  auto z = [&] { return noise ? r.normal() : 0.0; };
  Contour c = sample_contour(profile_curve(t.profile), kContourPoints,
                             noise ? 2.0 * r.uniform() - 1.0 : 0.0);
  for (std::size_t j = 0; j < c.size(); ++j)
    c.y[j] += assumed_error::kLength * z(), c.z[j] += assumed_error::kLength * z();
  c.error = assumed_error::kLength;
  in.contour = c;
  const double vo = t.velocity_ratio * kMeanVelocity;
  in.velocity = {vo * (1.0 + assumed_error::kRelative * z()), assumed_error::kRelative * vo};
  in.viscosity = {kViscosity, 0.0};
  return in;
}

// One synthetic measurement of the truth t, as an experimentalist would give it with no error
// options: L, a_app and v_O with infer's assumed errors, mu exact.
// noise false: the truth itself, with the same errors.
InferInput measure(const Truth& t, Draws& r, bool noise) {
  InferInput in;
  const double vo = t.velocity_ratio * kMeanVelocity;
  auto z = [&] { return noise ? r.normal() : 0.0; };
  in.metric[kLength] = {t.length + assumed_error::kLength * z(), assumed_error::kLength};
  in.metric[kApparentSize] = {t.apparent + assumed_error::kApparentSize * z(),
                              assumed_error::kApparentSize};
  in.velocity = {vo * (1.0 + assumed_error::kRelative * z()), assumed_error::kRelative * vo};
  in.viscosity = {kViscosity, 0.0};
  return in;
}

// The runs of the points, from the cache or run now (`jobs` at once); their summaries.
std::vector<nlohmann::json> run_points(const std::string& program, const common::Scene& base,
                                       const std::vector<Point>& points, const fs::path& cache,
                                       int jobs, bool cached_only, const std::string& label) {
  std::vector<std::function<nlohmann::json()>> tasks;
  for (const Point& p : points)
    tasks.push_back([&, p] {
      common::Scene s = base;
      s.size_ratio = p.a, s.ca = p.ca;
      const fs::path dir = cache / run_name(p);
      const CaseRun cr{s, dir, label + ": " + run_name(p), 3600.0};
      if (has_summary(dir) && !foreign_case(cr).empty())
        throw InputError("study", "--cache: " + dir.string() + " holds another case (" +
                                      foreign_case(cr) + "); remove it to rerun");
      if (!has_summary(dir) && !cached_only && run_case(program, cr, false)) {
        std::error_code ec;
        for (const char* f : {"result.h5", "result.xmf", ".lock", "status.json"})
          fs::remove(dir / f, ec);
      }
      return read_summary(dir);
    });
  return run_jobs(tasks, jobs);
}

}  // namespace capsule::compare::synthetic
