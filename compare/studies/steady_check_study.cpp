// capsule study steady-check: whether a steady verdict of the axisymmetric model is where the
// flow ends. At small Ca and a/R below 1 the shape criterion (a rate) can hold while the rear
// still moves; every verdict is therefore checked by a steady solve from the accepted state
// (common/run/steady_drive.hpp, steady_check()), and a verdict it does not confirm lets the run
// go on. For each case and level two `capsule run` processes: the default run (the checked
// verdict) and a long run to t = 30 that never stops early (--steady-tol 1e-9), the answer
// both verdicts are measured against. The criterion's own first verdict is read off the
// default run's history at the time of its first rejected verdict (or is the checked one when
// none was rejected).
//
// Writes steady_check.csv; runs kept in the cache (finished ones reused, so that an
// interrupted study resumes).

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/run/io.hpp"
#include "compare/cases/case_runs.hpp"
#include "compare/cases/results.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/studies/studies.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

struct Case {
  double size_ratio, ca;
};
// Small Ca, a/R 0.6-0.9: where the rear dimple deepens slowly.
constexpr Case kCases[] = {{0.6, 0.002}, {0.6, 0.005}, {0.7, 0.002},
                           {0.7, 0.01},  {0.8, 0.005}, {0.9, 0.01}};
constexpr int kLevels[] = {3, 4, 5};
constexpr double kLongEnd = 30.0;

common::Scene scene_of(const Case& c, int level, bool long_run) {
  common::Scene s;
  s.model = common::ModelKind::Axisym;
  s.size_ratio = c.size_ratio, s.ca = c.ca, s.mesh = level;
  if (long_run) s.t_end = kLongEnd, s.steady_tol = 1e-9;
  s.quiet = true;
  return s;
}

// A run's folder in the cache, relative to it: l<level>_a<a/R>_ca<Ca>/{default,long}.
std::string run_name(const Case& c, int level, bool long_run) {
  char name[64];
  std::snprintf(name, sizeof name, "l%d_a%g_ca%g/%s", level, c.size_ratio, c.ca,
                long_run ? "long" : "default");
  return name;
}

// The run from the cache, or run now (unless `run` is false); its summary, or null.
nlohmann::json run_of(const std::string& program, const Case& c, int level, bool long_run,
                      const fs::path& cache, bool run) {
  const std::string name = run_name(c, level, long_run);
  const fs::path dir = cache / name;
  const CaseRun cr{scene_of(c, level, long_run), dir, "steady-check: " + name,
                   level <= 4 ? 600.0 : 3600.0};
  if (has_summary(dir) && !foreign_case(cr).empty())
    throw InputError("study", "--cache: " + dir.string() + " holds another case (" +
                                  foreign_case(cr) + "); remove it to rerun");
  if (!has_summary(dir) && run && run_case(program, cr, false)) {
    std::error_code ec;
    for (const char* f : {"result.h5", ".lock", "status.json"}) fs::remove(dir / f, ec);
  }
  return read_summary(dir);
}

// L, L_a and v of the history.csv row at time t (the last row at or before it); its columns
// are common::History::names: t, area, volume, length, axial_length, velocity, ...
std::array<double, 3> history_at(const fs::path& csv, double t) {
  const std::vector<std::vector<double>> h = read_csv_columns(csv, 6);
  std::array<double, 3> found{NAN, NAN, NAN};
  for (std::size_t i = 0; i < h[0].size() && h[0][i] <= t + 1e-9; ++i)
    found = {h[3][i], h[4][i], h[5][i]};
  return found;
}

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// One row: the checked verdict and the criterion's first one against the long run.
std::string row(const Case& c, int level, const nlohmann::json& d, const nlohmann::json& l,
                const fs::path& dir) {
  std::ostringstream o;
  o << level << ',' << c.size_ratio << ',' << c.ca << ',';
  if (d.is_null() || l.is_null()) return o.str() + "not run" + std::string(13, ',') + "\n";
  const nlohmann::json m = d.value("metrics", nlohmann::json::object());
  const nlohmann::json lm = l.value("metrics", nlohmann::json::object());
  const std::array<double, 3> checked = {json_number(m, "length"), json_number(m, "axial_length"),
                                         json_number(m, "velocity")};
  const std::array<double, 3> ref = {json_number(lm, "length"), json_number(lm, "axial_length"),
                                     json_number(lm, "velocity")};
  const nlohmann::json k = d.value("steady_check", nlohmann::json::object());
  const std::vector<double> rejected = k.value("rejected_at", std::vector<double>{});
  const double t = json_number(d, "time");
  // No verdict at all (the criterion never held): nothing for the criterion alone either.
  const bool verdict = !rejected.empty() || d.value("outcome", "") == "steady";
  const double t_criterion = !verdict ? NAN : rejected.empty() ? t : rejected.front();
  const std::array<double, 3> first = !verdict ? std::array<double, 3>{NAN, NAN, NAN}
                                      : rejected.empty()
                                          ? checked
                                          : history_at(dir / "history.csv", t_criterion);
  std::string times;
  for (double r : rejected) times += (times.empty() ? "" : ";") + cell(r);
  const nlohmann::json come = k.value("change_to_come", nlohmann::json::object());
  double change = k.value("confirmed", false) ? 0.0 : NAN;  // only a confirmed one bounds it
  for (const char* key : {"length", "axial_length", "velocity"})
    change = std::max(change, std::abs(json_number(come, key)));
  o << d.value("outcome", "?") << ',' << cell(t) << ',' << k.value("confirmed", false) << ','
    << times << ',' << cell(change) << ',' << cell(t_criterion);
  for (int i = 0; i < 3; ++i) o << ',' << cell(first[i] / ref[i] - 1.0);
  for (int i = 0; i < 3; ++i) o << ',' << cell(checked[i] / ref[i] - 1.0);
  o << ',' << cell(json_number(d, "wall_seconds")) << ',' << cell(json_number(l, "wall_seconds"))
    << '\n';
  return o.str();
}

}  // namespace

bool steady_check_study(const std::string& program, const WorkPrecisionRuns& runs,
                        const fs::path& cache, const fs::path& out) {
  std::ostringstream o;
  o << "level,size_ratio,ca,outcome,t,confirmed,rejected_at,change_to_come,criterion_t,"
       "criterion_error_length,criterion_error_axial_length,criterion_error_velocity,"
       "error_length,error_axial_length,error_velocity,wall_seconds,long_wall_seconds\n";
  for (const int level : kLevels)
    for (const Case& c : kCases) {
      const bool run = !runs.cached_only && (!runs.quick || level <= 4);
      const nlohmann::json d = run_of(program, c, level, false, cache, run);
      const nlohmann::json l = run_of(program, c, level, true, cache, run);
      o << row(c, level, d, l, cache / run_name(c, level, false));
    }
  fs::create_directories(out);
  common::write_text_atomic(out / "steady_check.csv", o.str());
  std::printf("wrote %s\n", (out / "steady_check.csv").string().c_str());
  return true;
}

}  // namespace capsule::compare
