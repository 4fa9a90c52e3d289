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

enum class ValueKind { Name, Number, Integer };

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
/// The --out check of every command: empty when out may be written, else the message.
std::string out_problem(const std::filesystem::path& out);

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

}  // namespace capsule::compare
