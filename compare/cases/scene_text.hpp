#pragma once
// A scene as text (DESIGN section 9): the scene options with their case-file keys, flags and
// help lines, their validation into a Scene (so that a bad value is echoed back exactly as
// typed), and the comparisons the comparison layer makes between the cases of run folders.
// The command line (compare/cli) binds these fields to options; case files (case_file.hpp)
// read and write them.

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/physics/scene.hpp"

namespace capsule::compare {

/// Invalid input found below the command line (a folder of another kind, a database of the
/// wrong shape): the command line prints it as one line and exits with status 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string command, const std::string& message)
      : std::runtime_error(message), command_(std::move(command)) {}
  const std::string& command() const { return command_; }

 private:
  std::string command_;
};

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

/// Parses and validates raw into s; on failure what is wrong (its message() is the line).
std::optional<common::ValidationError> to_scene(const RawScene& raw, common::Scene& s);

/// Resolves --model auto in place (DESIGN section 9: the axisymmetric model wherever the
/// scene is axisymmetric) and returns why; empty when the model was given.
std::string resolve_model(common::Scene& s);

/// The items of a comma-separated option value.
std::vector<std::string> split_list(const std::string& text);
/// The items of a comma-separated option value, strictly: nullopt for an empty list or an
/// empty item ("", "a,", ",a", "a,,b"), which split_list would silently drop or keep.
std::optional<std::vector<std::string>> strict_list(const std::string& text);
/// What a command's output folder may already be: its own kind, known by a file or folder the
/// command always writes there (any of `markers`), or a folder holding nothing but `also` (the
/// files a sweep puts in a case folder before its run). `what` names the kind in the refusal,
/// as "a sweep folder".
struct OutKind {
  std::string what;
  std::vector<std::string> markers, also;
};
/// The --out check of every command: empty when out may be written, else the message. A folder
/// is refused when it is not writable, or when it holds anything and is not of the command's
/// kind (`kind`; none: any folder), so that nothing a user made is mixed with or replaced by
/// a command's files.
/// `flag` names the option in the message.
std::string out_problem(const std::filesystem::path& out, const OutKind* kind = nullptr,
                        const std::string& flag = "--out");
/// The first parameter that changes a result (every scene field but threads, out, quiet)
/// in which `found` differs from `wanted`, as "--size-ratio 0.9, not 0.8"; empty if none.
std::string scene_difference(const common::Scene& found, const common::Scene& wanted);
/// The scene of a run folder's case.toml; nullopt when it has none or it is not valid.
std::optional<common::Scene> folder_scene(const std::filesystem::path& dir);
/// Shortest text that parses back to the same double (command lines, folder names).
std::string exact_number(double v);

}  // namespace capsule::compare
