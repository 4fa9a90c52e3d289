#pragma once
// The pieces every subcommand of the capsule program shares (DESIGN section 9): the scene
// options as typed text (so that a bad value is echoed back exactly), their validation into
// a Scene, output folders, and the Subcommand interface with one factory per subcommand
// (each in its own file, cli_<name>.cpp).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/scene.hpp"

namespace capsule::compare {

enum class ValueKind { Name, Number, Integer, Flag };

/// One scene option: its case-file key (the Scene / summary.json name), its flag, the kind
/// of value, its default and its help line (with range and unit).
struct SceneField {
  const char* key;
  const char* flag;
  ValueKind kind;
  const char* fallback;
  const char* help;
};
const std::vector<SceneField>& scene_fields();
const SceneField* scene_field_by_key(const std::string& key);

/// Scene options as typed: key -> text, plus the two that are not case parameters.
struct RawScene {
  std::map<std::string, std::string> values;  // every key of scene_fields()
  std::string out;
  bool quiet = false;
  RawScene();  // the defaults of scene_fields()
};

/// Adds every scene option (or only `keys`) to app, bound to raw.
void add_scene_options(CLI::App* app, RawScene& raw, const std::vector<std::string>& keys = {});

/// Parses and validates raw into s; on failure what is wrong (its message() is the line).
std::optional<common::ValidationError> to_scene(const RawScene& raw, common::Scene& s);

/// runs/<timestamp>-<name>
std::filesystem::path default_out(const std::string& name);
/// runs/<timestamp>-<prefix>-<model>-<scene>-a<A>-ca<C>
std::filesystem::path default_out(const std::string& prefix, const common::Scene& s);
/// The items of a comma-separated option value.
std::vector<std::string> split_list(const std::string& text);
/// The items of a comma-separated option value, strictly: nullopt for an empty list or an
/// empty item ("", "a,", ",a", "a,,b"), which split_list would silently drop or keep.
std::optional<std::vector<std::string>> strict_list(const std::string& text);
/// The values of the list option `flag` (text "a,b,c"), each validated as the scene field
/// `key` ("ca" or "size_ratio") on top of raw, all distinct; empty, or the refusal line
/// (range: the allowed interval, as "(0, 10]").
std::string scene_list(const RawScene& raw, const std::string& key, const std::string& flag,
                       const std::string& text, const std::string& range,
                       std::vector<double>& values);
/// The --out check of every command: empty when out may be written, else the message.
std::string out_problem(const std::filesystem::path& out);
/// The --out folder of a command: the given one when the option was given (an empty name
/// is refused, not replaced by the default), else `fallback`. Returns out_problem's line.
std::string choose_out(const CLI::App& app, const std::string& given,
                       const std::filesystem::path& fallback, std::filesystem::path& out);
/// The first option given to app that its mode does not use (not in `used`), as the line
/// "<flag>: <value> is not allowed; allowed: <mode> takes <used>"; empty when none.
std::string unused_option(const CLI::App& app, const std::vector<std::string>& used,
                          const std::string& mode);
/// The first parameter that changes a result (every scene field but threads, out, quiet)
/// in which `found` differs from `wanted`, as "--size-ratio 0.9, not 0.8"; empty if none.
std::string scene_difference(const common::Scene& found, const common::Scene& wanted);
/// The scene of a run folder's case.toml; nullopt when it has none or it is not valid.
std::optional<common::Scene> folder_scene(const std::filesystem::path& dir);
/// Shortest text that parses back to the same double (command lines, folder names).
std::string exact_number(double v);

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
std::unique_ptr<Subcommand> add_study(CLI::App& parent);
std::unique_ptr<Subcommand> add_plot(CLI::App& parent);
std::unique_ptr<Subcommand> add_bench(CLI::App& parent);
std::unique_ptr<Subcommand> add_infer(CLI::App& parent);
std::unique_ptr<Subcommand> add_sweep(CLI::App& parent, const std::string& program);

}  // namespace capsule::compare
