#pragma once
// The pieces every subcommand of the capsule program shares (DESIGN section 9): the scene
// options bound to CLI11, output folders, the one-line refusal with exit status 2, and the
// Subcommand interface with one factory per subcommand (each in its own file, cli_<name>.cpp).
// This folder is the only code that sees CLI11 and exit statuses.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compare/cases/scene_text.hpp"
#include "compare/cli/program.hpp"

namespace capsule::compare {

/// Adds every scene option (or only `keys`) to app, bound to raw.
void add_scene_options(CLI::App* app, RawScene& raw, const std::vector<std::string>& keys = {});

/// runs/<timestamp>-<name>
std::filesystem::path default_out(const std::string& name);
/// runs/<timestamp>-<prefix>-<model>-<scene>-a<A>-ca<C>
std::filesystem::path default_out(const std::string& prefix, const common::Scene& s);
/// The values of the list option `flag` (text "a,b,c"), each validated as the scene field
/// `key` ("ca" or "size_ratio") on top of raw, all distinct; empty, or the refusal line
/// (range: the allowed interval, as "(0, 10]").
std::string scene_list(const RawScene& raw, const std::string& key, const std::string& flag,
                       const std::string& text, const std::string& range,
                       std::vector<double>& values);
/// The kinds of output folder that more than one command checks (OutKind).
inline const OutKind kRunFolder{
    "a run folder", {"case.toml"}, {"input.toml", "run.log", "run.lock"}};
inline const OutKind kSweepFolder{"a sweep folder", {"sweep.json"}, {}};
inline const OutKind kWorkPrecisionCache{
    "a work-precision cache", {"reference", "a0.9_ca0.01"}, {}};
inline const OutKind kSteadyCheckCache{"a steady-check cache", {"l3_a0.6_ca0.002"}, {}};
inline const OutKind kCoverageCache{"a coverage cache", {"coverage.json"}, {}};
inline const OutKind kLawsCache{"a laws cache", {"laws.json"}, {}};
/// A study's folder, known by the table the study NAME always writes.
OutKind study_kind(const std::string& name);
/// The --out folder of a command: the given one when the option was given (an empty name
/// is refused, not replaced by the default), else `fallback`. Returns out_problem's line.
std::string choose_out(const CLI::App& app, const std::string& given,
                       const std::filesystem::path& fallback, std::filesystem::path& out,
                       const OutKind& kind);
/// The first option given to app that its mode does not use (not in `used`), as the line
/// "<flag>: <value> is not allowed; allowed: <mode> takes <used>"; empty when none.
std::string unused_option(const CLI::App& app, const std::vector<std::string>& used,
                          const std::string& mode);

/// One line on stderr and exit status 2 (DESIGN section 9).
int input_error(const std::string& command, const std::string& message);
/// The exit status of a command of the layers below: 0 when it finished (true), 1 when it
/// failed (false, its reason already printed), 2 for the InputError it throws.
int exit_status(const std::function<bool()>& command);

/// A subcommand: its options live in the object, execute() runs it once parsed.
class Subcommand {
 public:
  virtual ~Subcommand() = default;
  virtual int execute() = 0;
  CLI::App* app = nullptr;
};

std::unique_ptr<Subcommand> add_run(CLI::App& parent);
std::unique_ptr<Subcommand> add_camax(CLI::App& parent);
std::unique_ptr<Subcommand> add_compare(CLI::App& parent, const std::string& program);
std::unique_ptr<Subcommand> add_study(CLI::App& parent, const std::string& program);
std::unique_ptr<Subcommand> add_plot(CLI::App& parent);
std::unique_ptr<Subcommand> add_bench(CLI::App& parent);
std::unique_ptr<Subcommand> add_infer(CLI::App& parent);
std::unique_ptr<Subcommand> add_sweep(CLI::App& parent, const std::string& program);
std::unique_ptr<Subcommand> add_report(CLI::App& parent, const std::string& program);

}  // namespace capsule::compare
