// capsule report: the generated records of docs/ (STYLE rule 17: a table in docs/ is written
// by the command that measured it). It runs the work-precision study (its runs reused from the
// cache), the main job (`capsule compare`, the reference case) and the bench, and writes
//   validation.md   mesh convergence of each model and membrane with observed orders, the
//                   two models against each other level by level, the reference comparison;
//   performance.md  the bench table, the wall time of every work-precision run, the cost of
//                   the main job;
// beside work_precision.csv and work_precision.{png,pdf}. Every table names the command that
// made it and the program version.

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/physics/profile.hpp"
#include "common/run/io.hpp"
#include "common/run/version.hpp"
#include "compare/cases/case_runs.hpp"
#include "compare/cases/results.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/figures/gnuplot.hpp"
#include "compare/studies/studies.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

// What `command` printed on stdout (stderr dropped), and whether it exited 0.
bool command_output(const std::string& command, std::string& out) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen((command + " 2>/dev/null").c_str(), "r"),
                                             ::pclose);
  if (!pipe) return false;
  std::array<char, 4096> buf{};
  out.clear();
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe.get())) > 0;)
    out.append(buf.data(), n);
  return ::pclose(pipe.release()) == 0;
}

std::string today() {
  const std::time_t now = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d", std::localtime(&now));
  return b;
}

// The CPU model and the core count, for the records' headers.
std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

std::string provenance(const std::string& command) {
  return "Made by `" + command + "` (capsule " + common::version_string() + ", " + today() + ", " +
         machine() + ").\n\n";
}

// work_precision.csv as rows of named cells.
using Row = std::map<std::string, std::string>;
std::vector<Row> read_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::vector<std::string> header;
  std::vector<Row> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!l.empty() && l.back() == ',') cells.emplace_back();
    return cells;
  };
  while (std::getline(in, line) && !line.empty() && line[0] == '#') {
  }
  header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    Row r;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) r[header[k]] = cells[k];
    rows.push_back(r);
  }
  return rows;
}

double number(const Row& r, const std::string& key) {
  const auto it = r.find(key);
  if (it == r.end() || it->second.empty()) return NAN;
  return std::strtod(it->second.c_str(), nullptr);
}

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Mesh convergence: per (case, model, membrane) the errors of each level and the observed
// order p = log2(e_l / e_(l+1)) of the profile gap (each level halves the element size).
std::string convergence_section(const std::vector<Row>& rows, const std::string& command) {
  std::ostringstream o;
  o << "## Mesh convergence of each model\n\n" << provenance(command);
  o << "Errors against the finest run of the same model and membrane (the reference level); "
       "relative in L, v and dP, the profile gap in ell; p is the observed order of the "
       "profile gap between consecutive levels. Plain runs are time-stepped to the steady "
       "criterion, tension-field runs solved with `--steady`.\n\n";
  o << "| case | model | membrane | level | outcome | L | v | dP | profile gap | p |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  const Row* previous = nullptr;
  for (const Row& r : rows) {
    const bool same_series = previous && previous->at("case") == r.at("case") &&
                             previous->at("model") == r.at("model") &&
                             previous->at("membrane") == r.at("membrane");
    const double e = number(r, "error_profile");
    const double e0 = same_series ? number(*previous, "error_profile") : NAN;
    const double p = e > 0 && e0 > 0 ? std::log2(e0 / e) : NAN;
    o << "| " << r.at("case") << " | " << r.at("model") << " | " << r.at("membrane") << " | "
      << r.at("level") << " | " << r.at("state") << " | ";
    if (r.at("reference_level") == r.at("level"))
      o << "reference | | | | |\n";
    else
      o << fmt("%.2e", number(r, "error_length")) << " | "
        << fmt("%.2e", number(r, "error_velocity")) << " | "
        << fmt("%.2e", number(r, "error_pressure_drop")) << " | " << fmt("%.2e", e) << " | "
        << fmt("%.2f", p) << " |\n";
    previous = &r;
  }
  return o.str() + "\n";
}

// The two models against each other at each level both ran, from the cached profiles.
std::string models_section(const std::vector<Row>& rows, const fs::path& cache,
                           const std::string& command) {
  std::ostringstream o;
  o << "## The two models against each other\n\n" << provenance(command);
  o << "3D against axisymmetric at the same level number and membrane: relative differences "
       "3D / axisym - 1 of L, v, dP and the profile gap (largest distance of a 3D yz-profile "
       "point to the axisymmetric profile, ell).\n\n";
  o << "| case | membrane | level | L | v | dP | profile gap |\n|---|---|---|---|---|---|---|\n";
  for (const Row& td : rows) {
    if (td.at("model") != "3d" || !std::isfinite(number(td, "length"))) continue;
    for (const Row& ax : rows) {
      if (ax.at("model") != "axisym" || ax.at("case") != td.at("case") ||
          ax.at("membrane") != td.at("membrane") || ax.at("level") != td.at("level") ||
          !std::isfinite(number(ax, "length")))
        continue;
      const std::string mem = td.at("membrane") == "plain" ? "plain" : "tension_field";
      const fs::path base = cache / td.at("case");
      const common::Profile p3 =
          read_profile_csv(base / ("threed_l" + td.at("level") + "_" + mem) / "profile.csv");
      const common::Profile pa =
          read_profile_csv(base / ("axisym_l" + ax.at("level") + "_" + mem) / "profile.csv");
      const double gap = p3.size() > 1 && pa.size() > 1 ? common::profile_distance(p3, pa) : NAN;
      auto diff = [&](const char* k) { return number(td, k) / number(ax, k) - 1.0; };
      o << "| " << td.at("case") << " | " << td.at("membrane") << " | " << td.at("level") << " | "
        << fmt("%+.2e", diff("length")) << " | " << fmt("%+.2e", diff("velocity")) << " | "
        << fmt("%+.2e", diff("extra_pressure_drop")) << " | " << fmt("%.4f", gap) << " |\n";
    }
  }
  return o.str() + "\n";
}

std::string timing_section(const std::vector<Row>& rows, const std::string& command) {
  std::ostringstream o;
  o << "## Wall time of each model, level and membrane\n\n" << provenance(command);
  o << "The runs of the work-precision study, each a `capsule run` process (3D on 2 threads, "
       "axisymmetric on one; tension-field by `--steady`, first guesses included; plain by time "
       "stepping). The time is the process's CPU time over its threads, the wall time it takes "
       "on cores of its own whatever else shares the machine. A run reused from the cache keeps "
       "the time it was measured with.\n\n";
  o << "| case | model | membrane | level | outcome | threads | time s |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows)
    o << "| " << r.at("case") << " | " << r.at("model") << " | " << r.at("membrane") << " | "
      << r.at("level") << " | " << r.at("state") << " | " << r.at("threads") << " | "
      << fmt("%.1f", number(r, "wall_seconds")) << " |\n";
  return o.str() + "\n";
}

// The main job, run afresh: its comparison line and both models' costs.
std::string reference_section(const std::string& program, const fs::path& dir, std::string& costs) {
  const std::string command = "capsule compare";
  std::string out;
  const bool ok = command_output(
      shell_quoted(program) + " compare --quiet --out " + shell_quoted(dir.string()), out);
  std::ostringstream o;
  o << "## The reference case, both models (the main job)\n\n" << provenance(command);
  const nlohmann::json c = read_json(dir / "comparison.json");
  if (!ok || c.is_null()) {
    o << "The main job failed; its output:\n\n```\n" << out << "```\n\n";
    return o.str();
  }
  o << "a/R 1.1, Ca 0.05, plain neo-Hookean membrane; axisymmetric level 3, 3D level 2. From "
       "`comparison.json`:\n\n| quantity | value |\n|---|---|\n";
  for (const char* k : {"profile_distance", "taut_profile_distance", "rear_pole_difference",
                        "cross_section_deviation", "tau1_max_difference", "length_difference",
                        "velocity_difference", "pressure_drop_difference"})
    o << "| " << k << " | " << fmt("%+.4f", json_number(c, k)) << " |\n";
  const nlohmann::json ax = read_json(dir / "axisym" / "summary.json");
  const nlohmann::json td = read_json(dir / "threed" / "summary.json");
  std::ostringstream p;
  p << "## The main job's cost\n\n" << provenance(command);
  p << "| model | outcome | wall s | steps | rhs evaluations |\n|---|---|---|---|---|\n";
  for (const auto& [name, s] :
       {std::pair<const char*, const nlohmann::json&>{"axisym", ax}, {"3d (2 threads)", td}})
    p << "| " << name << " | " << s.value("outcome", "?") << " | "
      << fmt("%.1f", json_number(s, "wall_seconds")) << " | "
      << fmt("%.0f", json_number(s, "steps")) << " | "
      << fmt("%.0f", json_number(s, "rhs_evaluations")) << " |\n";
  costs = p.str() + "\n";
  return o.str() + "\n";
}

// Published numbers the models must meet: the rigid-sphere limit (Haberman & Sayre 1958, as
// quoted by Deen 1987) and the paper's section 4.4 capsules, each run afresh.
std::string published_section(const std::string& program, const fs::path& scratch) {
  std::ostringstream o;
  o << "## Published numbers\n\n";
  o << provenance("capsule run --size-ratio A --ca 0.002 --mesh 3");
  o << "A nearly rigid capsule (Ca = 0.002, axisymmetric level 3) against the freely suspended "
       "rigid sphere of Haberman & Sayre (1958, via Deen 1987; data/haberman_sayre.csv), whose "
       "reflection expansion truncated at (a/R)^5 has its own error of order (a/R)^6.\n\n"
       "| a/R | v_O / V | rigid sphere | difference |\n|---|---|---|---|\n";
  const std::vector<Row> hs = read_rows(data_dir() / "haberman_sayre.csv");
  for (const double l : {0.3, 0.5}) {
    double num = 0, den = 0;
    for (const Row& r : hs) {
      const double p = std::pow(l, number(r, "power"));
      num += number(r, "numerator") * p, den += number(r, "denominator") * p;
    }
    const fs::path dir = scratch / ("rigid_" + exact_number(l));
    std::string out;
    command_output(shell_quoted(program) + " run --quiet --mesh 3 --ca 0.002 --size-ratio " +
                       exact_number(l) + " --out " + shell_quoted(dir.string()),
                   out);
    const double v =
        json_number(read_json(dir / "summary.json").value("metrics", nlohmann::json()), "velocity");
    o << "| " << l << " | " << fmt("%.5f", v) << " | " << fmt("%.5f", 2 * num / den) << " | "
      << fmt("%+.2e", v / (2 * num / den) - 1) << " |\n";
  }
  o << "\n"
    << provenance(
           "capsule infer --pore square --length L --apparent-size A --velocity "
           "V --viscosity 1 --length-error 0.02 --apparent-size-error 0.01");
  o << "The paper's section 4.4 capsules (ovalbumin, square channel; data/section44_capsules.csv) "
       "inferred from the shipped square-pore database.\n\n"
       "| capsule | a/ell (paper) | Ca (paper) | G_s N/m (paper) |\n|---|---|---|---|\n";
  for (const Row& r : read_rows(data_dir() / "section44_capsules.csv")) {
    std::string out;
    command_output(shell_quoted(program) + " infer --json --pore square --length " +
                       r.at("length") + " --apparent-size " + r.at("apparent_size_ratio") +
                       " --velocity " + exact_number(number(r, "velocity_mm_s") * 1e-3) +
                       " --viscosity 1 --length-error 0.02 --apparent-size-error 0.01",
                   out);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(out);
    } catch (const nlohmann::json::exception&) {
    }
    auto value = [&](const char* k, const char* f) {
      if (!j.is_object() || !j.contains(k)) return std::string("-");
      return fmt(f, json_number(j[k], "value")) + " +- " + fmt(f, json_number(j[k], "error"));
    };
    o << "| " << r.at("capsule") << " | " << value("size_ratio", "%.3f") << " ("
      << r.at("size_ratio_min") << "-" << r.at("size_ratio_max") << ") | " << value("ca", "%.3f")
      << " (" << r.at("ca") << ") | " << value("shear_modulus", "%.3f") << " (" << r.at("g_s_N_m")
      << ") |\n";
  }
  return o.str() + "\n";
}

// The steady verdict against the long runs (study steady-check): per case and level the
// criterion's first verdict and the checked one, their largest relative error in L, L_a, v.
std::string steady_check_section(const std::vector<Row>& rows, const std::string& command) {
  std::ostringstream o;
  o << "## Steady verdicts against runs to t = 30\n\n" << provenance(command);
  o << "Axisymmetric model, plain membrane. The shape criterion bounds the rate of change; each "
       "of its verdicts is checked by a steady solve from the accepted state, and the run goes "
       "on where the solve does not converge to a stable state within 0.1 % of it. Errors: the "
       "largest relative error in L, L_a and v against the run to t = 30 that never stops "
       "early; 'criterion alone' is the first verdict, 'checked' the one the run reports.\n\n"
       "| level | a/R | Ca | criterion alone: t | error | checked: t | error | rejected at | "
       "change to come | outcome |\n|---|---|---|---|---|---|---|---|---|---|\n";
  auto worst = [](const Row& r, const std::string& prefix) {
    double e = 0.0;
    for (const char* k : {"length", "axial_length", "velocity"})
      e = std::max(e, std::abs(number(r, prefix + k)));
    return e;
  };
  double worst_criterion = 0.0, worst_checked = 0.0;
  for (const Row& r : rows) {
    if (r.at("outcome") == "not run") continue;
    // Worst cases over the verdicts: a run the criterion never called steady has none.
    const bool steady = r.at("outcome") == "steady";
    const double ec = r.at("criterion_t").empty() ? NAN : worst(r, "criterion_error_");
    const double ek = steady ? worst(r, "error_") : NAN;
    if (std::isfinite(ec)) worst_criterion = std::max(worst_criterion, ec);
    if (std::isfinite(ek)) worst_checked = std::max(worst_checked, ek);
    o << "| " << r.at("level") << " | " << r.at("size_ratio") << " | " << r.at("ca") << " | "
      << fmt("%.1f", number(r, "criterion_t")) << " | " << fmt("%.2e", ec) << " | "
      << fmt("%.1f", number(r, "t")) << " | " << fmt("%.2e", worst(r, "error_")) << " | "
      << (r.at("rejected_at").empty() ? "-" : r.at("rejected_at")) << " | "
      << fmt("%.1e", number(r, "change_to_come")) << " | " << r.at("outcome") << " |\n";
  }
  o << "\nLargest error over the verdicts: criterion alone " << fmt("%.2e", worst_criterion)
    << ", checked " << fmt("%.2e", worst_checked)
    << ". A run that ends `time_limit` has no verdict: its shape still moves at t = 40 (the "
       "error column then compares its t = 40 state).\n\n";
  return o.str();
}

}  // namespace

bool report_command(const std::string& program, const WorkPrecisionRuns& runs,
                    const fs::path& cache, const fs::path& steady_cache, const fs::path& out,
                    const std::vector<std::function<std::string()>>& sections) {
  const bool quick = runs.quick || runs.cached_only;
  fs::create_directories(out);
  const std::string wp = "capsule study work-precision" +
                         std::string(runs.cached_only ? " --cached"
                                     : runs.quick     ? " --quick"
                                                      : "") +
                         " --cache " + cache.string() + " --out " + out.string();
  if (!work_precision_study(program, runs, cache, out)) return false;
  const std::vector<Row> rows = read_rows(out / "work_precision.csv");
  const std::string sc = "capsule study steady-check" +
                         std::string(runs.cached_only ? " --cached"
                                     : runs.quick     ? " --quick"
                                                      : "") +
                         " --cache " + steady_cache.string() + " --out " + out.string();
  if (!steady_check_study(program, runs, steady_cache, out)) return false;
  const std::string steady = steady_check_section(read_rows(out / "steady_check.csv"), sc);

  // The main job in a scratch folder (its result.h5 is no record); the README shows its
  // profiles, so this command draws them too.
  std::string costs;
  const fs::path scratch =
      fs::temp_directory_path() / ("capsule-report-" + std::to_string(::getpid()));
  const std::string reference = reference_section(program, scratch, costs);
  std::error_code ec;
  fs::copy_file(scratch / "fig5a.png", out / "fig5a.png", fs::copy_options::overwrite_existing, ec);
  const std::string published = published_section(program, scratch / "published");
  fs::remove_all(scratch, ec);
  std::string bench;
  const std::string bench_command = std::string("capsule bench") + (quick ? " --quick" : "");
  const bool benched =
      command_output(shell_quoted(program) + " bench" + (quick ? " --quick" : ""), bench);

  std::ostringstream v;
  v << "# Validation records\n\nWritten by `capsule report` (" << common::version_string()
    << "); do not edit by hand: rerun it. The validation ladder itself (analytic limits, "
       "published numbers, conservation, the two models against each other) is asserted by "
       "the test suite (`ctest -L verification`); these tables are its measured numbers.\n\n"
    << "![Work-precision diagram](work_precision.png)\n\n"
    << convergence_section(rows, wp) << models_section(rows, cache, wp) << reference
    << "![Profiles of the reference case, both models](fig5a.png)\n\n"
    << published << steady;
  for (const auto& section : sections) v << section();
  common::write_text_atomic(out / "validation.md", v.str());

  std::ostringstream p;
  p << "# Performance records\n\nWritten by `capsule report` (" << common::version_string()
    << "); do not edit by hand: rerun it. Wall times on a shared machine vary by tens of per "
       "cent from run to run; compare like with like.\n\n"
    << "## The bench\n\n"
    << provenance(bench_command)
    << (benched ? "```\n" + bench + "```\n\n" : "The bench failed.\n\n") << costs
    << timing_section(rows, wp);
  common::write_text_atomic(out / "performance.md", p.str());
  std::printf("wrote %s, %s and work_precision.{csv,png,pdf}\n",
              (out / "validation.md").string().c_str(), (out / "performance.md").string().c_str());
  return benched;
}

}  // namespace capsule::compare
