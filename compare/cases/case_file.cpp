#include "compare/cases/case_file.hpp"

#include <toml++/toml.h>
#include <charconv>
#include <nlohmann/json.hpp>

namespace capsule::compare {

namespace {

// Shortest text that parses back to the same double.
std::string exact(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

const char* kind_name(ValueKind k) {
  return k == ValueKind::Name     ? "text"
         : k == ValueKind::Number ? "a number"
         : k == ValueKind::Flag   ? "true or false"
                                  : "an integer";
}

std::string type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    default:
      return "date/time";
  }
}

std::string first_line(std::string s) {
  if (const auto nl = s.find('\n'); nl != std::string::npos) s.resize(nl);
  return s;
}

}  // namespace

std::optional<std::string> read_case_file(const std::filesystem::path& file, RawScene& raw,
                                          std::set<std::string>& keys) {
  const std::string where = "--case " + file.string() + ": ";
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    return where +
           "a folder is not allowed; allowed: a TOML file of `run` options (a run "
           "folder's is " +
           (file / "case.toml").string() + ")";
  if (!std::filesystem::is_regular_file(file, ec))
    return where + "no such file is not allowed; allowed: a TOML file of `run` options";
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    return where + "line " + std::to_string(e.source().begin.line) + ": " +
           first_line(std::string(e.description())) +
           " is not allowed; allowed: a TOML file of `run` options";
  }
  for (const auto& [k, node] : table) {
    const std::string key(k.str());
    auto wrong = [&](const char* allowed) {
      return where + "key " + key + ": a value of TOML type " + type_name(node.type()) +
             " is not allowed; allowed: " + allowed;
    };
    if (key == "out") {
      if (!node.is_string()) return wrong("text (a folder)");
      raw.out = *node.value<std::string>();
    } else if (key == "quiet") {
      if (!node.is_boolean()) return wrong("true or false");
      raw.quiet = *node.value<bool>();
    } else if (const SceneField* f = scene_field_by_key(key)) {
      std::string text;
      if (f->kind == ValueKind::Flag && node.is_boolean())
        text = *node.value<bool>() ? "true" : "false";
      else if (f->kind == ValueKind::Name && node.is_string())
        text = *node.value<std::string>();
      else if (f->kind == ValueKind::Integer && node.is_integer())
        text = std::to_string(*node.value<long long>());
      else if (f->kind == ValueKind::Number && node.is_integer())
        text = std::to_string(*node.value<long long>());
      else if (f->kind == ValueKind::Number && node.is_floating_point())
        text = exact(*node.value<double>());
      else
        return wrong(kind_name(f->kind));
      raw.values[key] = text;
    } else {
      std::string allowed = "out, quiet";
      for (const SceneField& sf : scene_fields()) allowed += std::string(", ") + sf.key;
      return where + "key " + key + " is not allowed; allowed keys: " + allowed;
    }
    keys.insert(key);
  }
  return std::nullopt;
}

std::string case_toml(const common::Scene& s, const std::string& comment) {
  std::string t = "# capsule run --case case.toml reproduces this run";
  if (!comment.empty()) t += "\n# " + comment;
  t += "\n";
  // The scene's JSON (its persisted fields, listed once in common/scene.cpp) as TOML, in the
  // order of the options.
  const nlohmann::json j = nlohmann::json::parse(common::scene_to_json(s));
  for (const SceneField& f : scene_fields()) {
    const nlohmann::json& v = j.at(f.key);
    const std::string value = v.is_boolean()          ? (v.get<bool>() ? "true" : "false")
                              : v.is_string()         ? "\"" + v.get<std::string>() + "\""
                              : v.is_number_integer() ? std::to_string(v.get<long long>())
                                                      : exact(v.get<double>());
    t += std::string(f.key) + " = " + value + "\n";
  }
  return t;
}

}  // namespace capsule::compare
