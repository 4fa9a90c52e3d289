// capsule run: one case to its outcome (DESIGN section 9), from options, a case file
// (--case FILE.toml, options override it) or a checkpoint (--resume DIR).
//
// Sample runs:
//   capsule run --size-ratio 1.1 --ca 0.05 --out runs/reference
//   capsule run --model 3d --mesh 2 --threads 2 --out runs/ref3d
//   capsule run --case runs/reference/case.toml --out runs/again
//   capsule run --resume runs/ref3d

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "axisym/run.hpp"
#include "common/run/checkpoint.hpp"
#include "common/run/io.hpp"
#include "common/run/run_folder.hpp"
#include "compare/cases/case_file.hpp"
#include "compare/cli/cli.hpp"
#include "compare/pairing/first_guess.hpp"
#include "compare/pairing/run_checks.hpp"
#include "threed/run.hpp"

namespace capsule::compare {

namespace {

namespace fs = std::filesystem;

class RunCommand final : public Subcommand {
 public:
  explicit RunCommand(CLI::App& parent) {
    app = parent.add_subcommand("run", "run one case to its outcome");
    add_scene_options(app, raw_);
    app->add_option("--case", case_file_,
                    "TOML case file: every option above as a key (size_ratio = 1.1, model = "
                    "\"3d\", ...); options given here override it");
    app->add_option("--resume", resume_,
                    "continue a killed run from the checkpoint in its folder; the case is "
                    "the checkpoint's (only --quiet may be given with it)");
    app->add_flag("--overwrite", overwrite_,
                  "replace the finished (or never checkpointed) run in --out: its files go "
                  "first; a live run or a resumable checkpoint is never touched");
    app->add_option("--restart-steps", restart_steps_,
                    "internal steps between integrator restarts, each a checkpoint "
                    "(0: the model's default by mesh level); part of the trajectory")
        ->capture_default_str()
        ->type_name("INTEGER");
    app->add_option("--stall-seconds", stall_seconds_,
                    "end the run `stalled` after this many wall seconds without an accepted "
                    "step (0: ten times the longest step so far, at least 120 s)")
        ->capture_default_str()
        ->type_name("SECONDS");
    app->add_option("--first-guess", first_guess_,
                    "3D --steady: start the solve from the steady shape of the finished run "
                    "in this folder (same pore and a/ell, this level or the one below) instead "
                    "of the model's own first guess (continuation in Ca)")
        ->type_name("DIR");
    app->add_flag("--gmres-time-stepping", gmres_,
                  "3D: BDF Newton by GMRES on single-precision matrices (the route of level 4, "
                  "where the dense LU does not fit) also where the dense LU fits");
  }

  int execute() override {
    if (restart_steps_ < 0)
      return input_error("run", "--restart-steps: " + std::to_string(restart_steps_) +
                                    " is not allowed; allowed: an integer >= 0");
    if (!(stall_seconds_ >= 0.0) || !std::isfinite(stall_seconds_))
      return input_error("run", "--stall-seconds: " + std::to_string(stall_seconds_) +
                                    " is not allowed; allowed: a number of seconds >= 0");
    if (app->count("--resume") > 0) return resume();
    common::Scene s;
    if (const auto err = case_scene(s)) return input_error("run", *err);
    return run(s, nullptr);
  }

 private:
  // The scene of the options, on top of the case file when one is given.
  std::optional<std::string> case_scene(common::Scene& s) {
    RawScene merged = raw_;
    std::set<std::string> from_file;
    if (app->count("--case") > 0) {
      RawScene file;
      if (const auto err = read_case_file(case_file_, file, from_file)) return err;
      for (const SceneField& f : scene_fields())
        if (app->count(f.flag) == 0)
          merged.values[f.key] = file.values[f.key];
        else
          from_file.erase(f.key);
      if (app->count("--out") == 0) merged.out = file.out;
      if (app->count("--quiet") == 0) merged.quiet = file.quiet;
    }
    const auto err = to_scene(merged, s);
    if (!err) return std::nullopt;
    for (const SceneField& f : scene_fields())
      if (err->parameter == f.flag && from_file.count(f.key))
        return "--case " + case_file_ + ": key " + f.key + ": " + err->value +
               " is not allowed; allowed: " + err->allowed;
    return err->message();
  }

  int resume() {
    for (const CLI::Option* o : app->get_options())
      if (o->count() > 0 && o->get_name() != "--resume" && o->get_name() != "--quiet")
        return input_error("run", o->get_name() +
                                      ": is not allowed with --resume; allowed: --quiet (the "
                                      "case is the checkpoint's)");
    std::optional<common::Scene> scene;
    std::optional<common::Checkpoint> cp;
    if (const std::string why = read_resumable(scene, cp); !why.empty())
      return input_error("run", "--resume: " + resume_ +
                                    " is not allowed; allowed: a run folder with a valid "
                                    "checkpoint (" +
                                    why + ")");
    scene->out = resume_;
    scene->quiet = raw_.quiet;
    return run(*scene, &*cp);
  }

  // The case and checkpoint of --resume, or why they cannot be continued.
  std::string read_resumable(std::optional<common::Scene>& scene,
                             std::optional<common::Checkpoint>& cp) const {
    if (resume_.empty()) return "an empty folder name";
    const common::CheckpointCase c = common::read_checkpoint_case(resume_);
    if (!c.scene_json) return c.problem;
    scene = common::scene_from_json(*c.scene_json);
    if (!scene || common::validate(*scene) || scene->model == common::ModelKind::Auto)
      return "checkpoint.h5 holds no valid scene";
    try {
      cp = common::read_checkpoint(resume_);
    } catch (const std::exception& e) {
      return std::string("checkpoint.h5 is damaged: ") + e.what();
    }
    return checkpoint_problem(*scene, *cp);
  }

  int run(common::Scene s, const common::Checkpoint* from) {
    const std::string reason = resolve_model(s);
    if (s.model == common::ModelKind::ThreeD && s.scene == common::SceneKind::Entrance)
      return input_error("run",
                         "--scene: entrance is not allowed with --model 3d; "
                         "allowed: pore, shear, extension");
    if (const auto e = resource_problem(s)) return input_error("run", e->message());
    if (const std::string e = read_first_guess(s); !e.empty()) return input_error("run", e);
    if (app->count("--out") > 0 && raw_.out.empty())
      return input_error("run", "--out: an empty name is not allowed; allowed: a folder name");
    const fs::path out = s.out.empty() ? default_out("run", s) : fs::path(s.out);
    if (const std::string e = out_problem(out, &kRunFolder); !e.empty())
      return input_error("run", e);
    if (const std::string e = folder_problem(out, from != nullptr); !e.empty())
      return input_error("run", e);
    std::optional<common::RunFolderLock> lock = common::RunFolderLock::acquire(out);
    if (!lock)
      return input_error("run", "--out: " + out.string() +
                                    " is not allowed; allowed: a folder no live run writes to");
    if (overwrite_) common::clear_run_files(out);
    common::remove_temporaries(out);
    return run_locked(s, reason, out, from);
  }

  // What a folder holds that this run may not replace; empty when it may write there.
  std::string folder_problem(const fs::path& out, bool resuming) const {
    const std::string head = "--out: " + out.string() + " is not allowed; allowed: ";
    if (const auto pid = common::live_run_pid(out))
      return head + "a folder no live run writes to (process " + std::to_string(*pid) +
             " runs there)";
    if (resuming) return "";
    switch (common::folder_state(out)) {
      case common::FolderState::Resumable:
        return head +
               "a folder without a resumable run (it holds checkpoint.h5: continue it "
               "with capsule run --resume " +
               out.string() + ", or remove the folder)";
      case common::FolderState::Finished:
        if (!overwrite_)
          return head +
                 "a folder without another run's files (pass --overwrite to replace "
                 "them)";
        return "";
      case common::FolderState::Free:
        return "";
    }
    return "";
  }

  // --first-guess into guess_; the reason it cannot serve s, or empty.
  std::string read_first_guess(const common::Scene& s) {
    if (app->count("--first-guess") == 0) return "";
    if (s.model != common::ModelKind::ThreeD || !s.steady_solve)
      return "--first-guess: is not allowed here; allowed: with --model 3d --steady";
    std::string why;
    guess_ = folder_first_guess(s, first_guess_, why);
    if (!guess_.state.empty()) return "";
    return "--first-guess: " + first_guess_ +
           " is not allowed; allowed: the folder of a finished steady 3d run of the same pore "
           "and a/ell at this level or the one below (" +
           why + ")";
  }

  int run_locked(const common::Scene& s, const std::string& reason, const fs::path& out,
                 const common::Checkpoint* from) {
    common::write_text_atomic(out / "case.toml",
                              case_toml(s, reason.empty() ? "" : "model: " + reason));
    common::RunControl control;
    if (!s.quiet)
      control.progress = [](const std::string& line) {
        std::fprintf(stderr, "%s\n", line.c_str());
      };
    control.folder = out;
    control.restart_steps = restart_steps_;
    control.krylov_time_stepping = gmres_;
    control.stall_seconds = stall_seconds_;
    if (!guess_.state.empty()) {
      control.first_guess = guess_.state;
      control.first_guess_name = guess_.name;
      control.first_guess_is_flow_state = true;
      if (!s.quiet) std::fprintf(stderr, "first guess: %s\n", guess_.name.c_str());
    } else {
      set_first_guess(s, control, from != nullptr);
    }
    common::RunResult r = s.model == common::ModelKind::ThreeD ? threed::run(s, control, from)
                                                               : axisym::run(s, control, from);
    r.model_reason = reason;
    if (r.interrupted_by) {
      std::fprintf(stderr,
                   "capsule run: interrupted by %s at t = %.4g; nothing written but the live "
                   "files%s\n",
                   r.interrupted_by == SIGINT ? "SIGINT" : "SIGTERM", r.time,
                   fs::exists(out / "checkpoint.h5")
                       ? (", and the checkpoint: capsule run --resume " + out.string()).c_str()
                       : " (no checkpoint yet)");
      return 128 + r.interrupted_by;
    }
    common::write_run(r, out);
    // The run is complete: its checkpoint would only let a user redo the end of it. A stalled
    // run keeps it: the last state before the stall, to resume from with other settings.
    if (r.outcome != common::Outcome::Stalled) fs::remove(out / "checkpoint.h5");
    std::printf(
        "%s at t = %.3g after %ld steps, %ld rhs, %.1f s: L = %.4f, L_a = %.4f, v = %.4f, "
        "volume = %.5f\nwrote %s\n",
        std::string(common::outcome_name(r.outcome)).c_str(), r.time, r.steps, r.rhs_evaluations,
        r.wall_seconds, r.metrics.length, r.metrics.axial_length, r.velocity, r.volume,
        out.string().c_str());
    if ((r.outcome == common::Outcome::Stalled || r.outcome == common::Outcome::Diverged) &&
        !r.note.empty()) {
      std::fflush(stdout);
      std::fprintf(stderr, "%s: %s\n", std::string(common::outcome_name(r.outcome)).c_str(),
                   r.note.c_str());
    }
    if (r.folds)
      std::printf(
          "folds: the membrane is hoop-compressed over %zu zone(s) (cross-section RMS %.4f ell "
          "at z = %.3f): the shape there depends on the mesh and need not be unique (summary.json "
          "\"folds\")\n",
          r.folds->zone_z.size(), r.folds->cross_section_rms, r.folds->at_z);
    return 0;
  }

  RawScene raw_;
  std::string case_file_, resume_, first_guess_;
  FirstGuess guess_;
  bool overwrite_ = false;
  int restart_steps_ = 0;
  double stall_seconds_ = 0.0;
  bool gmres_ = false;
};

}  // namespace

std::unique_ptr<Subcommand> add_run(CLI::App& parent) {
  return std::make_unique<RunCommand>(parent);
}

}  // namespace capsule::compare
