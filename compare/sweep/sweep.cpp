// capsule sweep: one scene over a grid of (a/ell, Ca), each case a run folder, run locally
// (--jobs processes at once) or as a Slurm job array (--slurm), and collected into one CSV
// (database.csv) that charts and `capsule infer` read. The grid can grow: cases found in
// OUT/cases count whatever call made them, so a rerun or a wider grid runs only what is
// missing (DESIGN section 9, issue 12).
//
// Layout of OUT:
//   sweep.json          the base scene (every parameter but a/ell and Ca) and the last grid
//   cases/a<A>_ca<C>/   one run folder per case (case_runs.hpp: input.toml, run.log, ...)
//   slurm/              the case lists and array scripts of --slurm, and the tasks' logs
//   database.csv        one row per finished case: the scene, the outcome, the metrics
//   status.csv          one row per case folder: finished, queued or running, failed
//   README.md           how the database was made

#include <unistd.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>

#include "common/run/interrupt.hpp"
#include "common/run/version.hpp"
#include "compare/cases/case_file.hpp"
#include "compare/cases/case_runs.hpp"
#include "compare/cases/jobs.hpp"
#include "compare/cases/results.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/figures/figures.hpp"
#include "compare/sweep/database.hpp"
#include "compare/sweep/sweep.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

std::string case_name(double ratio, double ca) {
  return "a" + exact_number(ratio) + "_ca" + exact_number(ca);
}

common::Scene case_scene(const common::Scene& base, double ratio, double ca) {
  common::Scene s = base;
  s.size_ratio = ratio, s.ca = ca;
  s.quiet = true, s.out.clear();
  return s;
}

// Output of a shell command (its first line), or nullopt when it could not run or failed.
std::optional<std::string> command_output(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen((cmd + " 2>/dev/null").c_str(), "r"), pclose);
  if (!p) return std::nullopt;
  std::string out;
  std::array<char, 256> buf;
  while (std::fgets(buf.data(), buf.size(), p.get())) out += buf.data();
  if (pclose(p.release()) != 0) return std::nullopt;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// A case handed to Slurm and still queued or running: its folder's slurm_job names the
// array task, and squeue still lists it. Without squeue (no Slurm here) nothing is live.
bool live_in_slurm(const fs::path& dir) {
  std::ifstream in(dir / "slurm_job");
  std::string task;
  if (!(in >> task) || task.find_first_not_of("0123456789_") != std::string::npos) return false;
  const std::optional<std::string> q = command_output("squeue -h -o %i -j " + task);
  return q && !q->empty();
}

enum class CaseState { Finished, Live, Failed, NotRun, AboveCaMax };

const char* state_name(CaseState s) {
  switch (s) {
    case CaseState::Finished:
      return "finished";
    case CaseState::Live:
      return "queued_or_running";
    case CaseState::Failed:
      return "failed_or_interrupted";
    case CaseState::NotRun:
      return "not_run";
    case CaseState::AboveCaMax:
      return "above_ca_max";
  }
  return "?";
}

// The cases of OUT/cases that belong to this sweep's base scene, in (a/ell, Ca) order: the
// grid asked for now and any case folder made by an earlier call.
struct Case {
  double ratio, ca;
  fs::path dir;
};

bool no_steady_state(const std::string& outcome) {
  return outcome == "continuous_elongation" || outcome == "continuous_deformation";
}

// Per a/ell, the lowest Ca whose run elongated or deformed without end: Ca_max lies below
// it, so a case above it has no steady shape either and the sweep spends no run on it (the
// database's rows end at the last steady Ca, issue 12). One pass over the summaries; `row`
// restricts it to one a/ell.
using RowLimits = std::map<double, double>;
RowLimits row_limits(const std::vector<Case>& cases, std::optional<double> row = std::nullopt) {
  RowLimits limits;
  for (const Case& o : cases) {
    if (row && o.ratio != *row) continue;
    const nlohmann::json s = read_summary(o.dir);
    if (!s.is_object() || !no_steady_state(s.value("outcome", ""))) continue;
    auto [it, added] = limits.emplace(o.ratio, o.ca);
    if (!added) it->second = std::min(it->second, o.ca);
  }
  return limits;
}

bool above_ca_max(const RowLimits& limits, const Case& c) {
  const auto it = limits.find(c.ratio);
  return it != limits.end() && c.ca > it->second;
}

CaseState case_state(const RowLimits& limits, const Case& c) {
  if (has_summary(c.dir)) return CaseState::Finished;
  if (live_in_slurm(c.dir) || case_running(c.dir)) return CaseState::Live;
  if (above_ca_max(limits, c)) return CaseState::AboveCaMax;
  // A summary.json that does not parse (cut short) counts as an interrupted run: it runs again.
  if (fs::exists(c.dir / "run.log") || fs::exists(c.dir / "summary.json")) return CaseState::Failed;
  return CaseState::NotRun;
}

std::vector<Case> known_cases(const common::Scene& base, const fs::path& out,
                              const std::vector<double>& ratios, const std::vector<double>& cas) {
  std::map<std::pair<double, double>, fs::path> found;
  for (double r : ratios)
    for (double c : cas) found[{r, c}] = out / "cases" / case_name(r, c);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "cases", ec)) {
    RawScene raw;
    std::set<std::string> keys;
    common::Scene s;
    const fs::path input = e.path() / "input.toml";
    if (!fs::is_regular_file(input) || read_case_file(input, raw, keys) || to_scene(raw, s))
      continue;
    if (scene_difference(s, case_scene(base, s.size_ratio, s.ca)).empty() &&
        e.path().filename() == case_name(s.size_ratio, s.ca))
      found[{s.size_ratio, s.ca}] = e.path();
  }
  std::vector<Case> all;
  for (const auto& [key, dir] : found) all.push_back({key.first, key.second, dir});
  return all;
}

double metric(const nlohmann::json& s, const char* name) {
  return json_number(s.is_object() ? s.value("metrics", nlohmann::json()) : nlohmann::json(), name);
}

// A CSV field: numbers exactly (so that two collections of the same runs compare equal),
// empty where a metric is missing (NaN reads back as missing in pandas and gnuplot).
std::string field(double v) {
  return std::isfinite(v) ? exact_number(v) : "";
}

// database.csv and status.csv from the case folders; returns the counts per state.
std::map<CaseState, int> collect(const std::vector<Case>& cases, const fs::path& out) {
  std::map<CaseState, int> counts;
  std::ofstream db(out / "database.csv.tmp"), st(out / "status.csv.tmp");
  db << "size_ratio,ca,outcome,steady,length,axial_length,parachute_depth,apparent_size_ratio,"
        "velocity,extra_pressure_drop,tau1_max,tau2_min,area,volume,time,steady_criterion,"
        "steady_residual,pore,model,membrane,law,skalak_c,mesh_level,wall_element_size,"
        "steady_solve,metric_drift,stationary,version";
  for (const char* yz : {"y", "z"})
    for (int k = 0; k < kProfileSamples; ++k) db << ",profile_" << yz << '_' << k;
  db << '\n';
  st << "folder,size_ratio,ca,state,outcome,wall_seconds\n";
  const RowLimits limits = row_limits(cases);
  for (const Case& c : cases) {
    const CaseState state = case_state(limits, c);
    ++counts[state];
    const nlohmann::json s = read_summary(c.dir);
    const std::string outcome = s.is_null() ? "" : s.value("outcome", "");
    st << c.dir.filename().string() << ',' << exact_number(c.ratio) << ',' << exact_number(c.ca)
       << ',' << state_name(state) << ',' << outcome << ','
       << (s.is_null() ? "" : field(json_number(s, "wall_seconds"))) << '\n';
    if (state != CaseState::Finished) continue;
    const double length = metric(s, "length"), axial = metric(s, "axial_length");
    const auto& mesh = s.contains("mesh") ? s["mesh"] : nlohmann::json::object();
    const double drift = metric_drift(c.dir);
    const bool stationary = charted_outcome(outcome, drift);
    db << exact_number(c.ratio) << ',' << exact_number(c.ca) << ',' << outcome << ','
       << (outcome == "steady" ? 1 : 0) << ',' << field(length) << ',' << field(axial) << ','
       << field(length - axial) << ',' << field(metric(s, "apparent_size_ratio")) << ','
       << field(metric(s, "velocity")) << ',' << field(metric(s, "extra_pressure_drop")) << ','
       << field(metric(s, "tau1_max")) << ',' << field(metric(s, "tau2_min")) << ','
       << field(metric(s, "area")) << ',' << field(metric(s, "volume")) << ','
       << field(json_number(s, "time")) << ',' << s.value("steady_criterion", "") << ','
       << field(json_number(s, "steady_residual")) << ',' << s.value("pore", "") << ','
       << s.value("model", "") << ',' << s.value("membrane", "") << ',' << s.value("law", "") << ','
       << field(folder_scene(c.dir) ? folder_scene(c.dir)->skalak_c : kNaN) << ','
       << s.value("mesh_level", 0) << ',' << field(json_number(mesh, "wall_element_size")) << ','
       << (s.contains("steady_solve") ? 1 : 0) << ',' << field(drift) << ',' << (stationary ? 1 : 0)
       << ',' << s.value("version", "");
    const std::vector<double> profile = profile_samples(read_profile_csv(c.dir / "profile.csv"));
    for (int k = 0; k < 2 * kProfileSamples; ++k)
      db << ',' << (profile.empty() ? "" : field(profile[k]));
    db << '\n';
  }
  db.close(), st.close();
  fs::rename(out / "database.csv.tmp", out / "database.csv");
  fs::rename(out / "status.csv.tmp", out / "status.csv");
  return counts;
}

std::string joined(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + exact_number(x);
  return s;
}

// The sweep's command line, for README.md: the base scene's result-changing options.
std::string command_line(const common::Scene& b, const std::vector<double>& ratios,
                         const std::vector<double>& cas) {
  std::ostringstream c;
  c << "capsule sweep --model " << common::name(b.model) << " --pore " << common::name(b.pore)
    << " --membrane " << common::name(b.membrane) << " --law " << common::name(b.law)
    << " --skalak-c " << exact_number(b.skalak_c) << " --mesh " << b.mesh << " --t-end "
    << exact_number(b.t_end) << " --steady-criterion " << common::name(b.steady_criterion)
    << " --steady-tol " << exact_number(b.steady_tol) << " --wall-mesh "
    << exact_number(b.wall_mesh) << (b.steady_solve ? " --steady" : "") << " --size-ratios "
    << joined(ratios) << " --ca " << joined(cas);
  return c.str();
}

std::string today() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
  return buf;
}

// The provenance of the finished cases: their wall time, the versions that made them and
// where their steady solves started (summary.json).
void write_cost(std::ostream& r, const std::vector<Case>& cases, int threads) {
  std::vector<double> walls;
  std::map<std::string, int> versions, starts;
  for (const Case& c : cases) {
    const nlohmann::json s = read_summary(c.dir);
    if (!s.is_object()) continue;
    walls.push_back(s.value("wall_seconds", 0.0));
    ++versions[s.value("version", "?")];
    if (s.contains("steady_solve") && s["steady_solve"].is_object()) {
      const std::string g = s["steady_solve"].value("first_guess", "");
      // What the solve started from, also inside a fallback's "after ... from <start>".
      auto has = [&](const char* k) { return g.find(k) != std::string::npos; };
      ++starts[has("verified steady shape of level") ? "the coarser level's steady shape"
               : has("the steady shape of ")         ? "a neighbouring Ca of its row"
               : has("axisymmetric")                 ? "the axisymmetric steady shape"
               : has("time-stepped state")           ? "a short time-stepped run"
               : g.empty()                           ? "none recorded"
                                                     : "other"];
    }
  }
  if (walls.empty()) return;
  std::sort(walls.begin(), walls.end());
  const double total = std::accumulate(walls.begin(), walls.end(), 0.0);
  char line[200];
  std::snprintf(line, sizeof line,
                "\nCost: %zu finished cases, %.1f h of wall time in all on %d thread(s) each "
                "(median %.0f s, longest %.0f s).\n",
                walls.size(), total / 3600, threads, walls[walls.size() / 2], walls.back());
  r << line << "\nMade by:\n\n";
  auto cases_of = [](int n) { return std::to_string(n) + (n == 1 ? " case" : " cases"); };
  for (const auto& [v, n] : versions) r << "- capsule " << v << ": " << cases_of(n) << "\n";
  if (starts.empty()) return;
  r << "\nSteady solves started from:\n\n";
  for (const auto& [g, n] : starts) r << "- " << g << ": " << cases_of(n) << "\n";
}

void write_readme(const fs::path& out, const common::Scene& base, const std::vector<Case>& cases,
                  const std::map<CaseState, int>& counts, const std::vector<double>& ratios,
                  const std::vector<double>& cas) {
  auto count = [&](CaseState s) { return counts.count(s) ? counts.at(s) : 0; };
  std::ofstream r(out / "README.md");
  r << "# capsule sweep: " << common::name(base.pore) << " pore, " << common::name(base.model)
    << " model\n\n"
    << "Collected on " << today() << " by capsule " << common::version_string() << " from "
    << cases.size() << " case folders in `cases/` (" << count(CaseState::Finished) << " finished, "
    << count(CaseState::Live) << " queued or running, " << count(CaseState::Failed)
    << " failed or interrupted, " << count(CaseState::NotRun) << " not run, "
    << count(CaseState::AboveCaMax) << " above Ca_max).\n\n"
    << "Last grid asked for:\n\n    " << command_line(base, ratios, cas) << "\n\n"
    << "Every case is a `capsule run` folder (`cases/a<a/ell>_ca<Ca>/`, its `case.toml`\n"
    << "reproduces it). `database.csv` has one row per finished case, sorted by a/ell then Ca:\n"
    << "lengths in ell, velocity v_O / V, extra_pressure_drop in mu V / ell, tensions in G_s,\n"
    << "parachute_depth = length - axial_length, apparent_size_ratio = a_app / ell (the yz\n"
    << "profile revolved about the axis, the paper's section 4.3), steady = 1 when the\n"
    << "outcome is steady (by `steady_criterion` to `steady_residual`); metric_drift = the\n"
    << "largest relative range of length, axial_length and velocity over the last "
    << exact_number(kDriftWindow) << " time\n"
    << "units; stationary = 1 when steady, or when the run reached its time limit with\n"
    << "metric_drift below " << exact_number(kStationaryDrift)
    << " (a plain membrane folded at the mesh scale: the shape flutters\n"
    << "in the folds, the metrics stand still); `capsule infer` charts the stationary rows.\n"
    << "profile_y_k, profile_z_k (k = 0.." << kProfileSamples - 1
    << ") = the yz profile at the reference angle theta / pi =\n"
    << "k / " << kProfileSamples - 1
    << " (front pole to rear pole; z from the centre of mass), for contour inference.\n"
    << "An empty field is a metric the run did not give. `status.csv` lists every case folder\n"
    << "and its state; above_ca_max: not run, a lower Ca of its a/ell elongated without end.\n";
  write_cost(r, cases, base.threads);
}

bool write_slurm(const std::string& program, const std::vector<Case>& todo, const fs::path& out,
                 int cpus, const std::string& options, bool submit) {
  const fs::path dir = out / "slurm";
  fs::create_directories(dir);
  const std::string stamp =
      std::to_string(std::chrono::duration_cast<std::chrono::seconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count()) +
      "_" + std::to_string(::getpid());  // two calls in one second write different files
  const fs::path list = fs::absolute(dir / ("cases_" + stamp + ".txt"));
  const fs::path script = fs::absolute(dir / ("array_" + stamp + ".sbatch"));
  {
    std::ofstream l(list);
    for (const Case& c : todo) l << c.dir.filename().string() << '\n';
    std::ofstream s(script);
    s << "#!/bin/bash\n"
      << "#SBATCH --job-name=capsule-sweep\n"
      << "#SBATCH --array=0-" << todo.size() - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << cpus << "\n"
      << "#SBATCH --output=\"" << fs::absolute(dir).string() << "/%A_%a.log\"\n"
      << "# Written by capsule sweep --slurm: task K runs the case on line K + 1 of\n"
      << "# " << list.string() << " into its folder, as `capsule sweep --jobs` would.\n"
      << "set -euo pipefail\n"
      << "case=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_quoted(list.string()) << ")\n"
      << "exec " << shell_quoted(program) << " sweep --run-case "
      << shell_quoted(fs::absolute(out / "cases").string()) << "/\"$case\"\n";
  }
  std::printf("wrote %s (%zu cases) and %s\n", script.string().c_str(), todo.size(),
              list.string().c_str());
  if (!submit) {
    std::printf("submit with: sbatch %s%s\n", options.empty() ? "" : (options + " ").c_str(),
                script.string().c_str());
    return true;
  }
  const std::optional<std::string> job =
      command_output("sbatch --parsable " + options + " " + shell_quoted(script.string()));
  if (!job || job->empty() || job->find_first_not_of("0123456789;") != std::string::npos) {
    std::fprintf(stderr,
                 "capsule sweep: internal error: sbatch failed (run `sbatch %s` to see "
                 "why)\n",
                 script.string().c_str());
    return false;
  }
  const std::string id = job->substr(0, job->find(';'));  // "id;cluster" on federations
  for (std::size_t k = 0; k < todo.size(); ++k)
    std::ofstream(todo[k].dir / "slurm_job") << id << '_' << k << '\n';
  std::printf(
      "submitted Slurm job array %s (%zu tasks); when it has finished: capsule sweep "
      "--collect --out %s\n",
      id.c_str(), todo.size(), out.string().c_str());
  return true;
}

// The finished steady case of c's row nearest to it in Ca whose final shape is at hand
// (result.h5: a case committed without it, from an earlier session, does not serve), for a
// 3D steady solve: it starts there instead of at the coarser level's steady shape, whose
// solve is about half the cost of a level-3 case. Empty when there is none.
fs::path continuation_guess(const common::Scene& base, const std::vector<Case>& cases,
                            const Case& c) {
  if (base.model != common::ModelKind::ThreeD || !base.steady_solve) return {};
  fs::path best;
  double gap = INFINITY;
  for (const Case& o : cases) {
    if (o.ratio != c.ratio || o.ca == c.ca || std::abs(o.ca - c.ca) >= gap) continue;
    if (!fs::exists(o.dir / "result.h5") || read_summary(o.dir).value("outcome", "") != "steady")
      continue;
    best = fs::absolute(o.dir), gap = std::abs(o.ca - c.ca);
  }
  return best;
}

// database.csv, status.csv and README.md from the case folders, and the counts printed.
void report(const common::Scene& base, const fs::path& out, const std::vector<double>& ratios,
            const std::vector<double>& cas, const std::vector<Case>& cases) {
  const std::map<CaseState, int> counts = collect(cases, out);
  write_readme(out, base, cases, counts, ratios, cas);
  auto count = [&](CaseState s) { return counts.count(s) ? counts.at(s) : 0; };
  std::printf(
      "%d finished, %d queued or running, %d failed or interrupted, %d not run, %d above "
      "Ca_max\n"
      "wrote %s\n",
      count(CaseState::Finished), count(CaseState::Live), count(CaseState::Failed),
      count(CaseState::NotRun), count(CaseState::AboveCaMax),
      (out / "database.csv").string().c_str());
}

}  // namespace

double metric_drift(const fs::path& dir) {
  std::ifstream in(dir / "history.csv");
  std::string line;
  if (!std::getline(in, line)) return kNaN;
  std::map<std::string, std::size_t> col;
  {
    const std::vector<std::string> header = split_csv_line(line);
    for (std::size_t k = 0; k < header.size(); ++k) col[header[k]] = k;
  }
  const std::array<const char*, 3> names = {"length", "axial_length", "velocity"};
  if (!col.count("t") ||
      std::any_of(names.begin(), names.end(), [&](const char* n) { return !col.count(n); }))
    return kNaN;
  std::vector<std::array<double, 4>> rows;  // t and the three metrics
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() < col.size()) continue;
    auto num = [&](const char* c) { return std::atof(f[col.at(c)].c_str()); };
    rows.push_back({num("t"), num(names[0]), num(names[1]), num(names[2])});
  }
  if (rows.empty() || rows.back()[0] - rows.front()[0] < kDriftWindow) return kNaN;
  double drift = 0;
  for (int k = 1; k <= 3; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& r : rows)
      if (r[0] >= rows.back()[0] - kDriftWindow) lo = std::min(lo, r[k]), hi = std::max(hi, r[k]);
    drift = std::max(drift, (hi - lo) / std::abs(rows.back()[k]));
  }
  return drift;
}

bool charted_outcome(const std::string& outcome, double drift) {
  return outcome == "steady" || (outcome == "time_limit" && drift < kStationaryDrift);
}

bool sweep_command(const std::string& program, const SweepOptions& o, const fs::path& out) {
  const common::Scene& base = o.base;
  // One base scene per folder: a sweep.json of another scene is refused, not mixed in.
  if (const nlohmann::json old = read_json(out / "sweep.json"); !old.is_null()) {
    const std::optional<common::Scene> s =
        common::scene_from_json(old.value("scene", nlohmann::json::object()).dump());
    const std::string diff = s ? scene_difference(case_scene(*s, base.size_ratio, base.ca),
                                                  case_scene(base, base.size_ratio, base.ca))
                               : "an unreadable scene";
    if (!diff.empty())
      throw InputError("sweep", "--out: " + out.string() +
                                    " is not allowed; allowed: a new folder or one of a "
                                    "sweep of the same scene (it holds " +
                                    diff + ")");
  }
  fs::create_directories(out / "cases");
  {
    nlohmann::json j = {{"scene", nlohmann::json::parse(common::scene_to_json(base))},
                        {"size_ratios", o.ratios},
                        {"ca", o.cas},
                        {"version", common::version_string()}};
    std::ofstream(out / "sweep.json") << j.dump(2) << '\n';
  }
  const std::vector<Case> cases = known_cases(base, out, o.ratios, o.cas);
  std::vector<Case> todo;
  const RowLimits limits = row_limits(cases);
  if (!o.collect_only)
    for (const Case& c : cases) {
      const CaseState st = case_state(limits, c);
      if (st == CaseState::Finished || st == CaseState::Live || st == CaseState::AboveCaMax)
        continue;
      // The input of a case is written before it is queued, so a Slurm task finds it.
      fs::create_directories(c.dir);
      std::ofstream(c.dir / "input.toml")
          << case_toml(case_scene(base, c.ratio, c.ca), "a case of capsule sweep");
      todo.push_back(c);
    }
  if (!base.quiet)
    std::fprintf(stderr, "sweep: %zu cases, %zu to run\n", cases.size(), todo.size());
  if (o.slurm && !todo.empty())
    if (!write_slurm(program, todo, out, base.threads, o.slurm_options, o.submit)) return false;
  int failures = 0;
  if (!o.slurm && !o.collect_only) {
    // One job per a/ell, its cases in rising Ca, so that each can start from its row's
    // last steady shape (continuation_guess).
    std::map<double, std::vector<Case>> rows;
    for (const Case& c : todo) rows[c.ratio].push_back(c);
    std::vector<std::function<bool()>> jobs;
    for (const auto& [ratio, row] : rows)
      jobs.push_back([&program, &cases, &base, row = row] {
        bool ok = true;
        for (const Case& c : row) {
          // Asked as each case starts: a lower Ca of its row may have elongated meanwhile.
          if (common::interrupt_signal() || above_ca_max(row_limits(cases, c.ratio), c)) break;
          char label[96];
          std::snprintf(label, sizeof label, "sweep: a/ell = %g, Ca = %g", c.ratio, c.ca);
          CaseRun run{case_scene(base, c.ratio, c.ca), c.dir, label};
          run.first_guess = continuation_guess(base, cases, c);
          ok = run_case(program, run, base.quiet) && ok;
        }
        return ok;
      });
    // A signal stops the cases (their process groups get SIGTERM) and no new one starts;
    // the sweep itself survives it to say so (compare/cli/program.cpp) and exit 130 or 143.
    const common::InterruptPolling polling;
    const std::vector<bool> ok = run_jobs(jobs, o.jobs);
    failures = int(std::count(ok.begin(), ok.end(), false));
    if (common::interrupt_signal()) return false;
  }
  report(base, out, o.ratios, o.cas, cases);
  return failures == 0;
}

bool sweep_collect(const fs::path& out) {
  const nlohmann::json j = read_json(out / "sweep.json");
  const std::optional<common::Scene> base = j.is_object() && j.contains("scene")
                                                ? common::scene_from_json(j["scene"].dump())
                                                : std::nullopt;
  if (!base || !j.contains("size_ratios") || !j.contains("ca"))
    throw InputError("sweep", "--out: " + out.string() +
                                  " is not allowed; allowed: a sweep folder (with a valid "
                                  "sweep.json)");
  const auto ratios = j["size_ratios"].get<std::vector<double>>();
  const auto cas = j["ca"].get<std::vector<double>>();
  report(*base, out, ratios, cas, known_cases(*base, out, ratios, cas));
  return true;
}

bool sweep_task(const std::string& program, const fs::path& dir) {
  // Tasks of one array run side by side, so each asks, as it starts, whether a lower Ca of
  // its a/ell has elongated already (as a --jobs run does).
  const fs::path out = dir.parent_path().parent_path();
  const nlohmann::json j = read_json(out / "sweep.json");
  const std::optional<common::Scene> base = j.is_object() && j.contains("scene")
                                                ? common::scene_from_json(j["scene"].dump())
                                                : std::nullopt;
  RawScene raw;
  std::set<std::string> keys;
  common::Scene s;
  if (base && !read_case_file(dir / "input.toml", raw, keys) && !to_scene(raw, s)) {
    const std::vector<Case> cases = known_cases(*base, out, {}, {});
    if (above_ca_max(row_limits(cases, s.size_ratio), {s.size_ratio, s.ca, dir})) {
      std::printf("%s: not run, a lower Ca of a/ell = %g elongated without end\n",
                  dir.string().c_str(), s.size_ratio);
      return true;
    }
  }
  return run_case_folder(program, dir);
}

}  // namespace capsule::compare
