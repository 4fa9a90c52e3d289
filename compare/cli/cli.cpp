#include "compare/cli/cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace capsule::compare {

namespace fs = std::filesystem;

void add_scene_options(CLI::App* app, RawScene& raw, const std::vector<std::string>& keys) {
  for (const SceneField& f : scene_fields()) {
    if (!keys.empty() && std::find(keys.begin(), keys.end(), f.key) == keys.end()) continue;
    if (f.kind == ValueKind::Flag) {
      std::string& value = raw.values[f.key];
      app->add_flag_callback(
          f.flag, [&value] { value = "true"; }, f.help);
      continue;
    }
    const char* type = f.kind == ValueKind::Name     ? "NAME"
                       : f.kind == ValueKind::Number ? "NUMBER"
                                                     : "INTEGER";
    app->add_option(f.flag, raw.values[f.key], f.help)->capture_default_str()->type_name(type);
  }
  app->add_option("--out", raw.out, "output folder (default runs/<timestamp>-<case>)")
      ->type_name("FOLDER");
  app->add_flag("--quiet", raw.quiet, "no progress lines on stderr");
}

std::filesystem::path default_out(const std::string& name) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return std::filesystem::path("runs") / (stamp + ("-" + name));
}

std::filesystem::path default_out(const std::string& prefix, const common::Scene& s) {
  char name[160];
  std::snprintf(name, sizeof name, "%s-%s-%s-a%g-ca%g", prefix.c_str(),
                std::string(common::name(s.model)).c_str(),
                std::string(common::name(s.scene)).c_str(), s.size_ratio, s.ca);
  return default_out(name);
}

std::string scene_list(const RawScene& raw, const std::string& key, const std::string& flag,
                       const std::string& text, const std::string& range,
                       std::vector<double>& values) {
  values.clear();
  const auto items = strict_list(text);
  if (!items)
    return flag + ": \"" + text + "\" is not allowed; allowed: a list a,b,c of numbers in " + range;
  for (const std::string& item : *items) {
    RawScene one = raw;
    one.values[key] = item;
    common::Scene s;
    // The scene check names the single option (--ca); the option given was the list. A
    // problem in another option is the caller's to report, with the base scene.
    auto err = to_scene(one, s);
    if (err && err->parameter == scene_field_by_key(key)->flag) {
      err->parameter = flag;
      return err->message();
    }
    const auto parsed = common::parse_double(item);
    const double v = err ? (parsed ? *parsed : NAN) : key == "ca" ? s.ca : s.size_ratio;
    // Two equal values would run into one case folder at once.
    if (std::find(values.begin(), values.end(), v) != values.end())
      return flag + ": " + text + " is not allowed; allowed: a list of distinct numbers";
    values.push_back(v);
  }
  return "";
}

OutKind study_kind(const std::string& name) {
  const std::string table = name == "stability"      ? "stability.csv"
                            : name == "film"         ? "film.json"
                            : name == "folds"        ? "folds.csv"
                            : name == "convergence"  ? "convergence.json"
                            : name == "steady-check" ? "steady_check.csv"
                            : name == "coverage"     ? "coverage.csv"
                            : name == "laws"         ? "laws.csv"
                                                     : "work_precision.csv";
  // work-precision, steady-check: a killed study is resumed in its folder, whose runs/ it has
  // begun.
  if (name == "work-precision" || name == "steady-check" || name == "coverage" || name == "laws")
    return {"a study " + name + " folder", {table, "runs"}, {}};
  return {"a study " + name + " folder", {table}, {}};
}

std::string choose_out(const CLI::App& app, const std::string& given, const fs::path& fallback,
                       fs::path& out, const OutKind& kind) {
  if (app.count("--out") > 0 && given.empty())
    return "--out: \"\" is not allowed; allowed: a folder name (leave --out out for the default)";
  out = app.count("--out") > 0 ? fs::path(given) : fallback;
  return out_problem(out, &kind);
}

std::string unused_option(const CLI::App& app, const std::vector<std::string>& used,
                          const std::string& mode) {
  auto is_used = [&](const std::string& name) {
    return name == "--help" || std::find(used.begin(), used.end(), name) != used.end();
  };
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_name().empty() || is_used(o->get_name())) continue;
    std::string value = o->get_expected_min() == 0 ? "given" : "";
    if (value.empty())
      for (const std::string& r : o->results()) value += (value.empty() ? "" : " ") + r;
    std::string list;
    for (const CLI::Option* u : app.get_options())
      if (!u->get_name().empty() && is_used(u->get_name()) && u->get_name() != "--help")
        list += (list.empty() ? "" : ", ") + u->get_name();
    return o->get_name() + ": " + (value.empty() ? "\"\"" : value) +
           " is not allowed; allowed: " + mode + " takes " + list;
  }
  return "";
}

int input_error(const std::string& command, const std::string& message) {
  // One line, whatever the value held (a value with a newline would make two).
  std::string line = message;
  for (std::size_t p = line.find('\n'); p != std::string::npos; p = line.find('\n', p))
    line.replace(p, 1, "\\n");
  std::fprintf(stderr, "capsule%s%s: %s\n", command.empty() ? "" : " ", command.c_str(),
               line.c_str());
  return 2;
}

int exit_status(const std::function<bool()>& command) {
  try {
    return command() ? 0 : 1;
  } catch (const InputError& e) {
    return input_error(e.command(), e.what());
  }
}

}  // namespace capsule::compare
