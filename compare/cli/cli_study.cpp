// capsule study NAME: where the methods fail, measured (stability of an explicit step,
// eq. 2.17; the thin-film limit; the 3D hoop-tension folds; 3D convergence against axisym),
// what each model's accuracy costs (work-precision), and whether a steady verdict is where the
// flow ends (steady-check).
//
// Sample runs:
//   capsule study stability --quick --out runs/stability
//   capsule study work-precision --quick --out runs/wp

#include <algorithm>

#include "compare/cli/cli.hpp"
#include "compare/studies/studies.hpp"

namespace capsule::compare {

namespace {

class StudyCommand final : public Subcommand {
 public:
  StudyCommand(CLI::App& parent, std::string program) : program_(std::move(program)) {
    app = parent.add_subcommand(
        "study",
        "where the methods fail: stability (eq. 2.17), film (thin-film limit), folds; "
        "convergence (3D against axisym under mesh refinement); work-precision (error "
        "against the cost of each model, level and membrane); steady-check (the checked steady "
        "verdict against runs to t = 30 at small Ca)");
    app->add_option("NAME", name_,
                    "stability | film | folds | convergence | work-precision | steady-check")
        ->required()
        ->type_name("NAME");
    app->add_flag("--quick", quick_,
                  "coarse meshes only (minutes, not hours; work-precision: no axisymmetric "
                  "level 5 and no 3D level 4 runs; steady-check: no level 5)");
    app->add_option("--out", out_, "output folder (default runs/<timestamp>-study-NAME)")
        ->type_name("FOLDER");
    app->add_flag("--cached", cached_,
                  "work-precision, steady-check: run nothing, redraw from the runs in the cache");
    app->add_option(
           "--cache", cache_,
           "work-precision, steady-check: the folder of its runs, finished ones reused (default "
           "OUT/runs)")
        ->type_name("FOLDER");
  }

  int execute() override {
    const std::vector<std::string> names = {"stability",   "film",           "folds",
                                            "convergence", "work-precision", "steady-check"};
    if (std::find(names.begin(), names.end(), name_) == names.end())
      return input_error("study", "NAME: " + name_ +
                                      " is not allowed; allowed: stability, film, folds, "
                                      "convergence, work-precision, steady-check");
    const bool cached_runs = name_ == "work-precision" || name_ == "steady-check";
    if (!cached_runs && app->count("--cache") > 0)
      return input_error("study", "--cache: " + cache_ +
                                      " is not allowed; allowed: only with work-precision or "
                                      "steady-check");
    std::filesystem::path out;
    if (const std::string e =
            choose_out(*app, out_, default_out("study-" + name_), out, study_kind(name_));
        !e.empty())
      return input_error("study", e);
    if (cached_runs) {
      const std::filesystem::path cache =
          cache_.empty() ? out / "runs" : std::filesystem::path(cache_);
      const bool wp = name_ == "work-precision";
      if (const std::string e = out_problem(cache, wp ? &kWorkPrecisionCache : &kSteadyCheckCache);
          !e.empty())
        return input_error("study", "--cache" + e.substr(e.find(':')));
      return exit_status([&] {
        return wp ? work_precision_study(program_, {quick_, cached_}, cache, out)
                  : steady_check_study(program_, {quick_, cached_}, cache, out);
      });
    }
    return exit_status([&] { return study_command(name_, quick_, out); });
  }

 private:
  std::string program_, name_, out_, cache_;
  bool quick_ = false, cached_ = false;
};

}  // namespace

std::unique_ptr<Subcommand> add_study(CLI::App& parent, const std::string& program) {
  return std::make_unique<StudyCommand>(parent, program);
}

}  // namespace capsule::compare
