// capsule sweep: one scene over a grid of (a/ell, Ca) into a database (sweep.cpp).
//
// Sample runs:
//   capsule sweep --pore square --mesh 2 --size-ratios 0.8,0.9 --ca 0.02,0.05 --jobs 2 --out db
//   capsule sweep --pore square --mesh 2 --size-ratios 0.8,0.9 --ca 0.02,0.05 --slurm --out db
//   capsule sweep --collect --out db

#include "compare/cli/cli.hpp"
#include "compare/sweep/sweep.hpp"

namespace capsule::compare {

namespace {

namespace fs = std::filesystem;

class SweepCommand final : public Subcommand {
 public:
  SweepCommand(CLI::App& parent, std::string program) : program_(std::move(program)) {
    app = parent.add_subcommand(
        "sweep",
        "one scene over a grid of (a/ell, Ca), each case a run folder (locally or as a Slurm "
        "job array), collected into OUT/database.csv");
    raw_.values["model"] = "auto";
    add_scene_options(app, raw_,
                      {"model", "pore", "ca", "law", "skalak_c", "membrane", "mesh", "t_end",
                       "threads", "steady_criterion", "steady_tol", "wall_mesh", "steady_solve"});
    // In a sweep --ca is the grid's list, required: no single default to show.
    app->get_option("--ca")
        ->description("Ca list, each in (0, 10] (required)")
        ->default_str("")
        ->type_name("LIST");
    app->add_option("--size-ratios", ratios_, "a/ell list, each in (0, 1.5] (required)")
        ->type_name("LIST");
    app->add_option("--jobs", jobs_, "cases run at once on this machine, 1..64")
        ->capture_default_str()
        ->type_name("INTEGER");
    app->add_flag("--slurm", slurm_,
                  "write a Slurm job array of the cases not finished (one task per case, "
                  "--threads CPUs each) and submit it with sbatch");
    app->add_option("--slurm-options", slurm_options_,
                    "--slurm: extra sbatch options, e.g. \"--partition=short --time=2:00:00\"")
        ->type_name("TEXT");
    app->add_flag("--no-submit", no_submit_, "--slurm: write the array script, do not submit");
    app->add_flag("--collect", collect_,
                  "only collect the case folders found in OUT into database.csv");
    // One Slurm array task (the script written by --slurm calls it; not in --help).
    run_case_option_ = app->add_option("--run-case", run_case_)->group("");
  }

  int execute() override {
    if (app->count("--run-case") > 0) {
      for (const CLI::Option* o : app->get_options())
        if (o->count() > 0 && o != run_case_option_)
          return input_error("sweep", o->get_name() +
                                          ": is not allowed with --run-case; allowed: nothing "
                                          "else (the case is the folder's input.toml)");
      return exit_status([&] { return sweep_task(program_, run_case_); });
    }
    if (app->count("--out") == 0)
      return input_error("sweep",
                         "--out: none is not allowed; allowed: the sweep's folder (new, or one "
                         "of an earlier call to resume or extend)");
    SweepOptions o;
    o.collect_only = collect_;
    o.slurm = slurm_;
    o.submit = !no_submit_;
    o.slurm_options = slurm_options_;
    if (collect_) return collect();
    if (slurm_ && app->count("--jobs") > 0)
      return input_error("sweep",
                         "--jobs: given with --slurm is not allowed; allowed: one of them "
                         "(Slurm decides how many tasks run at once)");
    if (!slurm_ && (app->count("--slurm-options") > 0 || no_submit_))
      return input_error("sweep", std::string(no_submit_ ? "--no-submit" : "--slurm-options") +
                                      ": without --slurm is not allowed; allowed: with --slurm");
    if (app->count("--size-ratios") == 0 || app->count("--ca") == 0)
      return input_error("sweep", std::string(app->count("--ca") ? "--size-ratios" : "--ca") +
                                      ": none is not allowed; allowed: a list a,b,c");
    if (const std::string e =
            scene_list(raw_, "size_ratio", "--size-ratios", ratios_, "(0, 1.5]", o.ratios);
        !e.empty())
      return input_error("sweep", e);
    if (const std::string e =
            scene_list(raw_, "ca", "--ca", raw_.values.at("ca"), "(0, 10]", o.cas);
        !e.empty())
      return input_error("sweep", e);
    RawScene first = raw_;
    first.values["ca"] = exact_number(o.cas.front());
    first.values["size_ratio"] = exact_number(o.ratios.front());
    if (const auto err = to_scene(first, o.base)) return input_error("sweep", err->message());
    const std::string why = resolve_model(o.base);
    const auto j = common::parse_int(jobs_);
    if (!j || *j < 1 || *j > 64)
      return input_error("sweep",
                         "--jobs: " + jobs_ + " is not allowed; allowed: an integer in 1..64");
    o.jobs = *j;
    if (const std::string e = out_problem(raw_.out, &kSweepFolder); !e.empty())
      return input_error("sweep", e);
    if (!why.empty() && !o.base.quiet)
      std::fprintf(stderr, "sweep: model %s (%s)\n",
                   std::string(common::name(o.base.model)).c_str(), why.c_str());
    return exit_status([&] { return sweep_command(program_, o, raw_.out); });
  }

 private:
  // --collect reads the base scene from OUT/sweep.json: nothing else may be given.
  int collect() {
    for (const CLI::Option* o : app->get_options())
      if (o->count() > 0 && o->get_name() != "--collect" && o->get_name() != "--out" &&
          o->get_name() != "--quiet")
        return input_error("sweep", o->get_name() +
                                        ": given with --collect is not allowed; allowed: "
                                        "--out, --quiet (the scene is OUT/sweep.json's)");
    return exit_status([&] { return sweep_collect(raw_.out); });
  }

  std::string program_;
  RawScene raw_;
  std::string ratios_, jobs_ = "2", slurm_options_, run_case_;
  bool slurm_ = false, no_submit_ = false, collect_ = false;
  const CLI::Option* run_case_option_ = nullptr;  // hidden: CLI11 names it ""
};

}  // namespace

std::unique_ptr<Subcommand> add_sweep(CLI::App& parent, const std::string& program) {
  return std::make_unique<SweepCommand>(parent, program);
}

}  // namespace capsule::compare
