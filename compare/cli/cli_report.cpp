// capsule report: regenerates the records of docs/ (validation.md, performance.md, the
// work-precision diagram) from the work-precision runs in the cache (finished ones reused),
// the main job and the bench.
//
// Sample runs:
//   capsule report                       (from the source tree: docs/ and data/work_precision)
//   capsule report --quick --out runs/report

#include "compare/cli/cli.hpp"
#include "compare/figures/gnuplot.hpp"
#include "compare/inverse/coverage.hpp"
#include "compare/inverse/law_study.hpp"
#include "compare/studies/studies.hpp"

namespace capsule::compare {

namespace {

class ReportCommand final : public Subcommand {
 public:
  ReportCommand(CLI::App& parent, std::string program) : program_(std::move(program)) {
    app = parent.add_subcommand(
        "report",
        "regenerate docs/validation.md, docs/performance.md and the work-precision diagram");
    app->add_option("--out", out_, "folder of the records (default docs)")->type_name("FOLDER");
    app->add_option("--cache", cache_,
                    "folder of the work-precision runs, finished ones reused (default "
                    "data/work_precision of the data folder)")
        ->type_name("FOLDER");
    app->add_option("--steady-check-cache", steady_cache_,
                    "folder of the steady-check runs, finished ones reused (default "
                    "data/steady_check of the data folder)")
        ->type_name("FOLDER");
    app->add_option("--coverage-cache", coverage_cache_,
                    "folder of the coverage study's runs (default data/coverage of the data "
                    "folder; its table is redrawn from them, nothing is run)")
        ->type_name("FOLDER");
    app->add_flag("--quick", runs_.quick,
                  "no axisymmetric level-5 and no 3D level-4 runs (the cached ones are used), the "
                  "bench's quick table");
    app->add_flag("--cached", runs_.cached_only,
                  "no work-precision run at all: the records from the runs in the cache");
  }

  int execute() override {
    std::filesystem::path out;
    if (const std::string e = choose_out(
            *app, out_, "docs", out, {"a records folder", {"validation.md", "performance.md"}, {}});
        !e.empty())
      return input_error("report", e);
    if (app->count("--cache") > 0 && cache_.empty())
      return input_error("report", "--cache: \"\" is not allowed; allowed: a folder name");
    const std::filesystem::path cache =
        cache_.empty() ? data_dir() / "work_precision" : std::filesystem::path(cache_);
    if (const std::string e = out_problem(cache, &kWorkPrecisionCache); !e.empty())
      return input_error("report", "--cache" + e.substr(e.find(':')));
    if (app->count("--steady-check-cache") > 0 && steady_cache_.empty())
      return input_error("report",
                         "--steady-check-cache: \"\" is not allowed; allowed: a folder name");
    const std::filesystem::path steady =
        steady_cache_.empty() ? data_dir() / "steady_check" : std::filesystem::path(steady_cache_);
    if (const std::string e = out_problem(steady, &kSteadyCheckCache); !e.empty())
      return input_error("report", "--steady-check-cache" + e.substr(e.find(':')));
    if (app->count("--coverage-cache") > 0 && coverage_cache_.empty())
      return input_error("report", "--coverage-cache: \"\" is not allowed; allowed: a folder name");
    const std::filesystem::path coverage =
        coverage_cache_.empty() ? data_dir() / "coverage" : std::filesystem::path(coverage_cache_);
    if (const std::string e = out_problem(coverage, &kCoverageCache); !e.empty())
      return input_error("report", "--coverage-cache" + e.substr(e.find(':')));
    // The coverage table, redrawn from its cached runs (they take an hour): none without them.
    std::vector<std::function<std::string()>> sections;
    if (std::filesystem::exists(coverage / "coverage.json"))
      sections.push_back(
          [this, coverage, out,
           shown = coverage_cache_.empty() ? std::string("data/coverage") : coverage_cache_] {
            CoverageRuns c;
            c.database = data_dir() / "square_pore" / "database.csv";
            c.cached_only = true;
            if (!coverage_study(program_, c, coverage, out)) return std::string();
            return coverage_section(
                out, "capsule study coverage --cached --cache " + shown + " --out " + out.string());
          });
    // The law table, redrawn from its cached runs in data/laws (the circular-pore databases of
    // both laws with the tension-field membrane).
    if (std::filesystem::exists(data_dir() / "laws" / "laws.json"))
      sections.push_back([this, out] {
        LawStudyRuns r;
        for (const char* db : {"circle_pore_tension_field", "circle_pore_tension_field_skalak"})
          r.databases.push_back(data_dir() / db / "database.csv");
        r.cached_only = true;
        if (!law_study(program_, r, data_dir() / "laws", out)) return std::string();
        return law_section(out,
                           "capsule study laws --cached --cache data/laws --database "
                           "data/circle_pore_tension_field/database.csv --compare-laws "
                           "data/circle_pore_tension_field_skalak/database.csv --out " +
                               out.string());
      });
    return exit_status(
        [&] { return report_command(program_, runs_, cache, steady, out, sections); });
  }

 private:
  std::string program_, out_, cache_, steady_cache_, coverage_cache_;
  WorkPrecisionRuns runs_;
};

}  // namespace

std::unique_ptr<Subcommand> add_report(CLI::App& parent, const std::string& program) {
  return std::make_unique<ReportCommand>(parent, program);
}

}  // namespace capsule::compare
