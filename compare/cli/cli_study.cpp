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
#include "compare/figures/gnuplot.hpp"
#include "compare/inverse/coverage.hpp"
#include "compare/inverse/law_study.hpp"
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
        "verdict against runs to t = 30 at small Ca); coverage (how often the intervals of "
        "infer hold the truth of off-grid runs); laws (how often infer --compare-laws names the "
        "law that made a capsule)");
    app->add_option("NAME", name_,
                    "stability | film | folds | convergence | work-precision | steady-check | "
                    "coverage | laws")
        ->required()
        ->type_name("NAME");
    app->add_flag("--quick", quick_,
                  "coarse meshes only (minutes, not hours; work-precision: no axisymmetric "
                  "level 5 and no 3D level 4 runs; steady-check: no level 5; coverage: 6 runs; "
                  "laws: 4 runs per law)");
    app->add_option("--out", out_, "output folder (default runs/<timestamp>-study-NAME)")
        ->type_name("FOLDER");
    app->add_flag("--cached", cached_,
                  "work-precision, steady-check, coverage, laws: run nothing, redraw from the "
                  "runs in the cache");
    app->add_option("--cache", cache_,
                    "work-precision, steady-check, coverage, laws: the folder of its runs, "
                    "finished ones reused (default OUT/runs)")
        ->type_name("FOLDER");
    app->add_option("--database", database_,
                    "coverage: the database.csv of capsule sweep whose intervals are checked; "
                    "laws: the first law's")
        ->capture_default_str()
        ->type_name("FILE");
    app->add_option("--compare-laws", laws_,
                    "laws: the database.csv files of the other laws (comma-separated), same pore")
        ->type_name("FILES");
    app->add_option("--runs", runs_,
                    "coverage, laws: off-grid runs (per law), 1..1000 (default 30, laws 12; "
                    "--quick 6, laws 4)")
        ->type_name("INTEGER");
    app->add_option("--seed", seed_, "coverage: seed of the random cases and errors, 0..2^31")
        ->capture_default_str()
        ->type_name("INTEGER");
  }

  int execute() override {
    const std::vector<std::string> names = {
        "stability",      "film",         "folds",    "convergence",
        "work-precision", "steady-check", "coverage", "laws"};
    if (std::find(names.begin(), names.end(), name_) == names.end())
      return input_error("study", "NAME: " + name_ +
                                      " is not allowed; allowed: stability, film, folds, "
                                      "convergence, work-precision, steady-check, coverage, laws");
    const bool sampled = name_ == "coverage" || name_ == "laws";
    const bool cached_runs = name_ == "work-precision" || name_ == "steady-check" || sampled;
    if (!cached_runs && app->count("--cache") > 0)
      return input_error("study", "--cache: " + cache_ +
                                      " is not allowed; allowed: only with work-precision, "
                                      "steady-check, coverage or laws");
    if (!sampled)
      for (const char* flag : {"--database", "--runs", "--seed"})
        if (app->count(flag) > 0)
          return input_error("study", std::string(flag) + ": with " + name_ +
                                          " is not allowed; allowed: only with coverage or laws");
    if (name_ != "laws" && app->count("--compare-laws") > 0)
      return input_error(
          "study", "--compare-laws: with " + name_ + " is not allowed; allowed: only with laws");
    CoverageRuns coverage;
    LawStudyRuns laws;
    if (sampled)
      if (const int rc = coverage_options(coverage)) return rc;
    if (name_ == "laws")
      if (const int rc = law_options(coverage, laws)) return rc;
    std::filesystem::path out;
    if (const std::string e =
            choose_out(*app, out_, default_out("study-" + name_), out, study_kind(name_));
        !e.empty())
      return input_error("study", e);
    if (cached_runs) {
      const std::filesystem::path cache =
          cache_.empty() ? out / "runs" : std::filesystem::path(cache_);
      const bool wp = name_ == "work-precision";
      const OutKind* kind = wp                    ? &kWorkPrecisionCache
                            : name_ == "coverage" ? &kCoverageCache
                            : name_ == "laws"     ? &kLawsCache
                                                  : &kSteadyCheckCache;
      if (const std::string e = out_problem(cache, kind); !e.empty())
        return input_error("study", "--cache" + e.substr(e.find(':')));
      return exit_status([&] {
        if (name_ == "coverage") return coverage_study(program_, coverage, cache, out);
        if (name_ == "laws") return law_study(program_, laws, cache, out);
        return wp ? work_precision_study(program_, {quick_, cached_}, cache, out)
                  : steady_check_study(program_, {quick_, cached_}, cache, out);
      });
    }
    return exit_status([&] { return study_command(name_, quick_, out); });
  }

 private:
  // The coverage study's options into c; 0, or the exit status of the refusal.
  int coverage_options(CoverageRuns& c) const {
    const auto runs = common::parse_int(runs_), seed = common::parse_int(seed_);
    if (app->count("--runs") > 0 && (!runs || *runs < 1 || *runs > 1000))
      return input_error("study",
                         "--runs: " + runs_ + " is not allowed; allowed: an integer in 1..1000");
    if (!seed || *seed < 0)
      return input_error(
          "study", "--seed: " + seed_ + " is not allowed; allowed: an integer in 0..2147483647");
    if (!std::filesystem::is_regular_file(database_))
      return input_error("study", "--database: " + database_ +
                                      " is not allowed; allowed: an existing database.csv of "
                                      "capsule sweep");
    c.database = database_;
    c.runs = app->count("--runs") > 0 ? *runs : quick_ ? 6 : 30;
    c.seed = unsigned(*seed);
    c.cached_only = cached_;
    return 0;
  }

  // The law study's options into l (after coverage_options: database, runs and seed); 0, or
  // the exit status of the refusal.
  int law_options(const CoverageRuns& c, LawStudyRuns& l) const {
    const std::optional<std::vector<std::string>> files = strict_list(laws_);
    if (!files || files->empty())
      return input_error("study", "--compare-laws: " + laws_ +
                                      " is not allowed; allowed: one or more existing "
                                      "database.csv files, comma-separated");
    l.databases = {c.database};
    for (const std::string& f : *files) {
      if (!std::filesystem::is_regular_file(f))
        return input_error("study", "--compare-laws: " + f +
                                        " is not allowed; allowed: an existing database.csv of "
                                        "capsule sweep");
      l.databases.push_back(f);
    }
    l.runs = app->count("--runs") > 0 ? c.runs : quick_ ? 4 : 12;
    l.seed = c.seed;
    l.cached_only = c.cached_only;
    return 0;
  }

  std::string program_, name_, out_, cache_, laws_;
  std::string database_ = (data_dir() / "square_pore" / "database.csv").string();
  std::string runs_ = "30", seed_ = "1";
  bool quick_ = false, cached_ = false;
};

}  // namespace

std::unique_ptr<Subcommand> add_study(CLI::App& parent, const std::string& program) {
  return std::make_unique<StudyCommand>(parent, program);
}

}  // namespace capsule::compare
