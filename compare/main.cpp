// capsule: the command-line program of capsule-pore (DESIGN section 9).
//
// Sample runs:
//   capsule run --model axisym --pore circle --scene pore --size-ratio 1.1 --ca 0.05
//   capsule run --scene entrance --size-ratio 1.1 --ca 0.05 --out runs/entrance
//   capsule camax --model axisym --pore circle --size-ratio 1.1 --tol 0.02
//   capsule bench
//
// Exit status: 0 when a run finished (whatever its outcome), 2 for invalid input (one
// line on stderr naming the parameter, the value and what is allowed; nothing written),
// 1 for an internal error.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <sstream>

#include "axisym/run.hpp"
#include "common/io.hpp"
#include "common/run_result.hpp"
#include "common/scene.hpp"
#include "compare/commands.hpp"
#include "threed/run.hpp"

namespace {

using capsule::common::Scene;

/// Options as typed, so that a bad value can be echoed back exactly.
struct RawScene {
  std::string model = "axisym", pore = "circle", scene = "pore", law = "neo-hookean";
  std::string skalak_c = "1", size_ratio = "1.1", ca = "0.05", mesh = "3", t_end = "40", dt = "0",
              threads = "1", entrance_b = "2", steady_tol = "5e-4", wall_mesh = "0";
  std::string out;
  bool quiet = false;
};

void add_scene_options(CLI::App* app, RawScene& r) {
  app->add_option("--model", r.model, "axisym | 3d | auto")->capture_default_str();
  app->add_option("--pore", r.pore, "circle | square")->capture_default_str();
  app->add_option("--scene", r.scene, "pore | entrance | shear | extension")->capture_default_str();
  app->add_option("--size-ratio", r.size_ratio, "a / ell, capsule radius over pore size")
      ->capture_default_str();
  app->add_option("--ca", r.ca, "capillary number mu V / G_s (unbounded: mu rate a / G_s)")
      ->capture_default_str();
  app->add_option("--law", r.law, "neo-hookean | skalak")->capture_default_str();
  app->add_option("--skalak-c", r.skalak_c, "Skalak area parameter C (K_s = G_s (1 + 2C))")
      ->capture_default_str();
  app->add_option("--mesh", r.mesh, "resolution level 1..5 (axisym: 8 * 2^level meridian elements)")
      ->capture_default_str();
  app->add_option("--t-end", r.t_end, "end time in ell / V")->capture_default_str();
  app->add_option("--dt", r.dt, "fixed time step in ell / V (explicit RK4); 0 = adaptive BDF")
      ->capture_default_str();
  app->add_option("--threads", r.threads, "threads")->capture_default_str();
  app->add_option("--entrance-b", r.entrance_b, "entrance hyperboloid r^2 = 1 + z^2 / b^2")
      ->capture_default_str();
  app->add_option("--steady-tol", r.steady_tol,
                  "steady when the area varies by less than this (relative) over tV/ell = 1")
      ->capture_default_str();
  app->add_option("--wall-mesh", r.wall_mesh,
                  "3D: wall element size over the central 4 ell (ends 1.6x); 0 = by --mesh "
                  "(0.35, 0.2, 0.14, 0.1, 0.07)")
      ->capture_default_str();
  app->add_option("--out", r.out, "output folder (default runs/<timestamp>-<case>)");
  app->add_flag("--quiet", r.quiet, "no progress lines on stderr");
}

/// Parses and validates; on failure returns the one-line message.
std::optional<std::string> to_scene(const RawScene& r, Scene& s) {
  using capsule::common::parse_double;
  using capsule::common::parse_int;
  s.model = r.model, s.pore = r.pore, s.scene = r.scene, s.law = r.law, s.quiet = r.quiet;
  s.out = r.out;
  std::map<std::string, std::string> raw;  // parameter -> text, for unparsable numbers
  auto num = [&](const char* flag, const std::string& text, double& v) {
    const auto p = parse_double(text);
    v = p ? *p : std::nan("");
    raw[flag] = text;
  };
  auto integer = [&](const char* flag, const std::string& text, int& v) {
    const auto p = parse_int(text);
    v = p ? *p : -1000000;
    raw[flag] = text;
  };
  num("--size-ratio", r.size_ratio, s.size_ratio);
  num("--ca", r.ca, s.ca);
  num("--skalak-c", r.skalak_c, s.skalak_c);
  num("--t-end", r.t_end, s.t_end);
  num("--dt", r.dt, s.dt);
  num("--entrance-b", r.entrance_b, s.entrance_b);
  num("--steady-tol", r.steady_tol, s.steady_tol);
  num("--wall-mesh", r.wall_mesh, s.wall_mesh);
  integer("--mesh", r.mesh, s.mesh);
  integer("--threads", r.threads, s.threads);
  if (auto e = capsule::common::validate(s)) {
    if (raw.count(e->parameter)) e->value = raw[e->parameter];
    return e->message();
  }
  return std::nullopt;
}

std::filesystem::path default_out(const std::string& prefix, const Scene& s) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  char name[160];
  std::snprintf(name, sizeof name, "%s-%s-%s-%s-a%g-ca%g", stamp, prefix.c_str(), s.model.c_str(),
                s.scene.c_str(), s.size_ratio, s.ca);
  return std::filesystem::path("runs") / name;
}

/// The items of a comma-separated option value.
std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) items.push_back(item);
  return items;
}

/// The --out check of every command: empty when out may be written, else the message.
std::string out_problem(const std::filesystem::path& out) {
  const std::string why = capsule::common::check_output_dir(out);
  return why.empty() ? why
                     : "--out: " + out.string() + " is not allowed; allowed: a writable folder (" +
                           why + ")";
}

// Testing aids of the checkpoint contract (not in --help): see threed::RunControl.
struct CheckpointTesting {
  int restart_steps = 0;
  int kill_after = 0;
};

int run_command(Scene s, const CheckpointTesting& testing = {},
                const std::filesystem::path& resume_dir = {}) {
  using namespace capsule;
  const std::string reason = compare::resolve_model(s);
  if (s.model == "3d" && s.scene == "entrance")
    return compare::input_error("run",
                                "--scene: entrance is not allowed with --model 3d; "
                                "allowed: pore, shear, extension");
  const std::filesystem::path out =
      s.out.empty() ? default_out("run", s) : std::filesystem::path(s.out);
  if (const std::string e = out_problem(out); !e.empty()) return compare::input_error("run", e);
  axisym::RunControl control;
  control.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  common::RunResult r;
  if (s.model == "3d") {
    threed::RunControl c3;
    c3.progress = control.progress;
    c3.checkpoint_dir = out;
    c3.restart_steps = testing.restart_steps;
    c3.kill_after_checkpoints = testing.kill_after;
    r = resume_dir.empty() ? threed::run(s, c3) : threed::resume(c3, s.quiet);
  } else {
    r = axisym::run(s, control);
  }
  r.model_reason = reason;
  common::write_run(r, out);
  // The run is complete: its checkpoint would only let a user redo the end of it.
  std::filesystem::remove(out / "checkpoint.h5");
  std::printf(
      "%s at t = %.3g after %ld steps, %ld rhs, %.2f s: L = %.4f, L_a = %.4f, v = %.4f, "
      "volume = %.5f\nwrote %s\n",
      std::string(common::outcome_name(r.outcome)).c_str(), r.time, r.steps, r.rhs_evaluations,
      r.wall_seconds, r.metrics.length, r.metrics.axial_length, r.velocity, r.volume,
      out.string().c_str());
  return 0;
}

}  // namespace

namespace capsule::compare {
int input_error(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "capsule %s: %s\n", command.c_str(), message.c_str());
  return 2;
}
}  // namespace capsule::compare

int main(int argc, char** argv) {
  using namespace capsule;
  CLI::App app{
      "capsule-pore: an elastic capsule flowing through a pore (axisymmetric and 3D models)."
      "\nUnits: lengths in ell (tube radius R or square half-side), velocities in the "
      "mean velocity V, time in ell / V, tensions in G_s."};
  app.require_subcommand(1);
  RawScene run_raw, camax_raw;
  CLI::App* run = app.add_subcommand("run", "run one case to its outcome");
  add_scene_options(run, run_raw);
  std::string resume;
  run->add_option("--resume", resume,
                  "continue a killed 3D run from the checkpoint in its folder; the case is "
                  "the checkpoint's (only --quiet may be given with it)");
  CheckpointTesting testing;
  run->add_option("--restart-steps", testing.restart_steps)->group("");
  run->add_option("--kill-after-checkpoints", testing.kill_after)->group("");

  CLI::App* camax = app.add_subcommand("camax", "bracket Ca_max by bisection on the outcome");
  add_scene_options(camax, camax_raw);
  std::string tol = "0.02";
  camax->add_option("--tol", tol, "relative width of the final bracket")->capture_default_str();
  bool continuation = false;
  std::string bracket;
  camax->add_option("--bracket", bracket,
                    "first two probes LO,HI (default: --ca and 1.5 x --ca); runs already in "
                    "OUT/probes count first");
  camax->add_flag("--continuation", continuation,
                  "axisym: also locate Ca_max as the fold of the steady branch (Newton, "
                  "pseudo-arclength; about 1 min at level 3)");

  CLI::App* cmp = app.add_subcommand(
      "compare", "run the axisymmetric and 3D models on one circular-pore scene and compare");
  RawScene cmp_raw;
  cmp_raw.mesh = "2", cmp_raw.threads = "2", cmp_raw.model = "3d";
  cmp->add_option("--size-ratio", cmp_raw.size_ratio, "a / R")->capture_default_str();
  cmp->add_option("--ca", cmp_raw.ca, "capillary number mu V / G_s")->capture_default_str();
  cmp->add_option("--mesh", cmp_raw.mesh, "3D level 1..5 (the axisymmetric model runs level 3)")
      ->capture_default_str();
  cmp->add_option("--law", cmp_raw.law, "neo-hookean | skalak")->capture_default_str();
  cmp->add_option("--skalak-c", cmp_raw.skalak_c, "Skalak area parameter C")->capture_default_str();
  cmp->add_option("--t-end", cmp_raw.t_end, "end time in R / V")->capture_default_str();
  cmp->add_option("--threads", cmp_raw.threads, "threads of the 3D run")->capture_default_str();
  cmp->add_option("--out", cmp_raw.out, "output folder (default runs/<timestamp>-compare-...)");
  cmp->add_flag("--quiet", cmp_raw.quiet, "no progress lines on stderr");
  bool chart = false;
  std::string jobs = "2";
  cmp->add_flag("--chart", chart,
                "chart both models over a comma-separated --ca list (one process per case)");
  cmp->add_option("--jobs", jobs, "--chart: cases run at once, 1..64")->capture_default_str();
  bool camax_table = false;
  std::string ratios = "0.8,0.9,1.0,1.1", levels = "1,2", table_tol = "0.05";
  cmp->add_flag("--camax", camax_table,
                "Ca_max of both models over --size-ratios (axisym level 3, 3D at each of "
                "--levels): camax.csv and camax.{png,pdf}; resumes from OUT");
  cmp->add_option("--size-ratios", ratios, "--camax: a/R list")->capture_default_str();
  cmp->add_option("--levels", levels, "--camax: 3D mesh levels 1..5")->capture_default_str();
  cmp->add_option("--tol", table_tol, "--camax: relative width of the 3D brackets")
      ->capture_default_str();

  CLI::App* study = app.add_subcommand(
      "study", "where the methods fail: stability (eq. 2.17), film (thin-film limit), folds");
  std::string study_name;
  bool study_quick = false;
  std::string study_out;
  study->add_option("NAME", study_name, "stability | film | folds")->required();
  study->add_flag("--quick", study_quick, "coarse meshes only (minutes, not an hour)");
  study->add_option("--out", study_out, "output folder (default runs/<timestamp>-study-NAME)");

  CLI::App* plot = app.add_subcommand("plot", "redraw the figures of a run or compare folder");
  std::string plot_dir;
  plot->add_option("DIR", plot_dir, "a run folder (summary.json) or a compare folder")->required();

  CLI::App* bench = app.add_subcommand("bench", "print the performance table");
  bool quick = false;
  bench->add_flag("--quick", quick, "fewer repetitions");
  std::string part = "all";
  bench->add_option("--part", part, "all | stokeslet")
      ->check(CLI::IsMember({"all", "stokeslet"}))
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::string what = e.what();
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    return compare::input_error(
        app.get_subcommands().empty() ? "" : app.get_subcommands()[0]->get_name(), what);
  }

  try {
    if (run->parsed()) {
      if (!resume.empty()) {
        for (const CLI::Option* o : run->get_options())
          if (o->count() > 0 && o->get_name() != "--resume" && o->get_name() != "--quiet")
            return compare::input_error("run", o->get_name() +
                                                   ": is not allowed with --resume; allowed: "
                                                   "--quiet (the case is the checkpoint's)");
        const threed::CheckpointCase c = threed::read_checkpoint_case(resume);
        if (!c.scene)
          return compare::input_error("run", "--resume: " + resume +
                                                 " is not allowed; allowed: a 3D run folder "
                                                 "with a checkpoint (" +
                                                 c.problem + ")");
        Scene s = *c.scene;
        s.out = resume;
        s.quiet = run_raw.quiet;
        return run_command(s, {}, resume);
      }
      Scene s;
      if (const auto err = to_scene(run_raw, s)) return compare::input_error("run", *err);
      return run_command(s, testing);
    }
    if (camax->parsed()) {
      Scene s;
      if (const auto err = to_scene(camax_raw, s)) return compare::input_error("camax", *err);
      const auto t = common::parse_double(tol);
      if (!t || *t <= 0.0 || *t >= 0.5)
        return compare::input_error(
            "camax", "--tol: " + tol + " is not allowed; allowed: a number in (0, 0.5)");
      compare::CamaxOptions o;
      o.tol = *t;
      o.continuation = continuation;
      if (!bracket.empty()) {
        const auto comma = bracket.find(',');
        const auto a = common::parse_double(bracket.substr(0, comma));
        const auto b = comma == std::string::npos ? std::nullopt
                                                  : common::parse_double(bracket.substr(comma + 1));
        if (!a || !b || *a <= 0.0 || *b <= *a || *b > 10.0)
          return compare::input_error("camax", "--bracket: " + bracket +
                                                   " is not allowed; allowed: LO,HI with "
                                                   "0 < LO < HI <= 10");
        o.first_pair = {{*a, *b}};
      }
      const std::filesystem::path out =
          s.out.empty() ? default_out("camax", s) : std::filesystem::path(s.out);
      if (const std::string e = out_problem(out); !e.empty())
        return compare::input_error("camax", e);
      return compare::camax_command(s, o, out);
    }
    if (cmp->parsed() && camax_table) {
      Scene s;
      std::vector<double> rs;
      for (const std::string& item : split_list(ratios)) {
        RawScene one = cmp_raw;
        one.size_ratio = item;
        // The scene check names --size-ratio; the option given was --size-ratios.
        if (const auto err = to_scene(one, s))
          return compare::input_error("compare", "--size-ratios" + err->substr(err->find(':')));
        rs.push_back(s.size_ratio);
      }
      std::vector<int> ls;
      for (const std::string& item : split_list(levels)) {
        const auto l = common::parse_int(item);
        if (!l || *l < 1 || *l > 5)
          return compare::input_error(
              "compare", "--levels: " + levels + " is not allowed; allowed: a list of 1..5");
        ls.push_back(*l);
      }
      const auto t = common::parse_double(table_tol);
      if (!t || *t <= 0.0 || *t >= 0.5)
        return compare::input_error(
            "compare", "--tol: " + table_tol + " is not allowed; allowed: a number in (0, 0.5)");
      if (rs.empty())
        return compare::input_error("compare",
                                    "--size-ratios: empty is not allowed; allowed: a list a,b,c");
      const std::filesystem::path out =
          s.out.empty() ? default_out("camax-table", s) : std::filesystem::path(s.out);
      if (const std::string e = out_problem(out); !e.empty())
        return compare::input_error("compare", e);
      return compare::camax_table_command(s, rs, ls, *t, out);
    }
    if (study->parsed()) {
      if (study_name != "stability" && study_name != "film" && study_name != "folds")
        return compare::input_error(
            "study", "NAME: " + study_name + " is not allowed; allowed: stability, film, folds");
      std::filesystem::path out = study_out;
      if (out.empty()) {
        Scene s;
        s.model = "both", s.scene = study_name;
        out = default_out("study", s);
      }
      if (const std::string e = out_problem(out); !e.empty())
        return compare::input_error("study", e);
      return compare::study_command(study_name, study_quick, out);
    }
    if (cmp->parsed() && chart) {
      // Each Ca of the list validated as a scene of its own.
      std::vector<double> cas;
      Scene s;
      for (const std::string& item : split_list(cmp_raw.ca)) {
        RawScene one = cmp_raw;
        one.ca = item;
        if (const auto err = to_scene(one, s)) return compare::input_error("compare", *err);
        cas.push_back(s.ca);
      }
      const auto j = common::parse_int(jobs);
      if (!j || *j < 1 || *j > 64)
        return compare::input_error(
            "compare", "--jobs: " + jobs + " is not allowed; allowed: an integer in 1..64");
      if (cas.empty())
        return compare::input_error("compare", "--ca: empty is not allowed; allowed: a list a,b,c");
      const std::filesystem::path out =
          s.out.empty() ? default_out("chart", s) : std::filesystem::path(s.out);
      if (const std::string e = out_problem(out); !e.empty())
        return compare::input_error("compare", e);
      std::error_code ec;
      const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
      return compare::chart_command(ec ? std::string(argv[0]) : self.string(), s, cas, *j, out);
    }
    if (cmp->parsed()) {
      Scene s;
      if (const auto err = to_scene(cmp_raw, s)) return compare::input_error("compare", *err);
      const std::filesystem::path out =
          s.out.empty() ? default_out("compare", s) : std::filesystem::path(s.out);
      if (const std::string e = out_problem(out); !e.empty())
        return compare::input_error("compare", e);
      return compare::compare_command(s, out);
    }
    if (plot->parsed()) {
      std::error_code ec;
      if (!std::filesystem::exists(std::filesystem::path(plot_dir) / "summary.json", ec) &&
          !std::filesystem::exists(std::filesystem::path(plot_dir) / "comparison.json", ec))
        return compare::input_error("plot", "DIR: " + plot_dir +
                                                " is not allowed; allowed: a folder with "
                                                "summary.json or comparison.json");
      return compare::plot_command(plot_dir);
    }
    if (bench->parsed()) return compare::bench_command(quick, part);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "capsule: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
