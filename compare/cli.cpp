#include "compare/cli.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <set>
#include <sstream>

#include "compare/case_file.hpp"
#include "compare/commands.hpp"

#include "common/io.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

const std::vector<SceneField>& scene_fields() {
  static const std::vector<SceneField> fields = {
      {"model", "--model", ValueKind::Name, "axisym", "axisym | 3d | auto"},
      {"pore", "--pore", ValueKind::Name, "circle", "circle | square (square: 3D only)"},
      {"scene", "--scene", ValueKind::Name, "pore", "pore | entrance | shear | extension"},
      {"size_ratio", "--size-ratio", ValueKind::Number, "1.1",
       "a / ell, capsule radius over pore size, in (0, 1.5]"},
      {"ca", "--ca", ValueKind::Number, "0.05",
       "capillary number mu V / G_s (unbounded: mu rate a / G_s), in (0, 10]"},
      {"law", "--law", ValueKind::Name, "neo-hookean", "neo-hookean | skalak"},
      {"skalak_c", "--skalak-c", ValueKind::Number, "1",
       "Skalak area parameter C (K_s = G_s (1 + 2C)), in (0, 100]"},
      {"membrane", "--membrane", ValueKind::Name, "plain",
       "plain (the law as it is, compression included: the paper's) | tension-field (the "
       "relaxed law: wrinkled where the plain one is compressed, no compression)"},
      {"mesh", "--mesh", ValueKind::Integer, "3",
       "resolution level 1..5 (axisym: 8 * 2^level meridian elements; 3D: icosahedron "
       "subdivisions)"},
      {"t_end", "--t-end", ValueKind::Number, "40", "end time in ell / V, in (0, 10000]"},
      {"dt", "--dt", ValueKind::Number, "0",
       "fixed time step in ell / V (explicit RK), in (0, 1]; 0 = adaptive BDF"},
      {"threads", "--threads", ValueKind::Integer, "1", "OpenMP threads (3D), 1..256"},
      {"entrance_b", "--entrance-b", ValueKind::Number, "2",
       "entrance hyperboloid r^2 = 1 + z^2 / b^2, b in (0.2, 20]"},
      {"steady_criterion", "--steady-criterion", ValueKind::Name, "shape",
       "shape (the largest normal velocity of the membrane in the capsule's frame, over V, "
       "below --steady-tol for tV/ell = 1) | area (the paper's: the area range over tV/ell = 1 "
       "below --steady-tol times 4 pi a^2)"},
      {"steady_tol", "--steady-tol", ValueKind::Number, "0",
       "steady tolerance in (0, 0.1]; 0 = the criterion's default (shape 3e-4, 1e-3 in the "
       "entrance scene; area 5e-4)"},
      {"wall_mesh", "--wall-mesh", ValueKind::Number, "0",
       "3D wall element size over the central 4 ell in ell (ends 1.6x), in [0.03, 0.5]; "
       "0 = by --mesh (0.35, 0.2, 0.14, 0.1, 0.07)"},
      {"steady_solve", "--steady", ValueKind::Flag, "false",
       "pore scenes: solve for the steady shape directly (Newton-Krylov with pseudo-transient "
       "continuation, then a stability check and a verification run) instead of time stepping"},
  };
  return fields;
}

const SceneField* scene_field_by_key(const std::string& key) {
  for (const SceneField& f : scene_fields())
    if (key == f.key) return &f;
  return nullptr;
}

RawScene::RawScene() {
  for (const SceneField& f : scene_fields()) values[f.key] = f.fallback;
}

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

std::optional<common::ValidationError> to_scene(const RawScene& raw, common::Scene& s) {
  using common::parse_double;
  using common::parse_int;
  auto text = [&](const char* key) { return raw.values.at(key); };
  // Names first, in the order of the options, each with its allowed list.
  using E = common::ValidationError;
  const auto model = common::parse_model(text("model"));
  if (!model) return E{"--model", text("model"), "axisym, 3d, auto"};
  const auto pore = common::parse_pore(text("pore"));
  if (!pore) return E{"--pore", text("pore"), "circle, square"};
  const auto scene = common::parse_scene(text("scene"));
  if (!scene) return E{"--scene", text("scene"), "pore, entrance, shear, extension"};
  const auto law = common::parse_law(text("law"));
  if (!law) return E{"--law", text("law"), "neo-hookean, skalak"};
  const auto membrane = common::parse_membrane(text("membrane"));
  if (!membrane) return E{"--membrane", text("membrane"), "plain, tension-field"};
  const auto steady = common::parse_steady_criterion(text("steady_criterion"));
  if (!steady) return E{"--steady-criterion", text("steady_criterion"), "shape, area"};
  s.model = *model, s.pore = *pore, s.scene = *scene, s.law = *law;
  s.membrane = *membrane;
  s.steady_criterion = *steady;
  s.steady_solve = text("steady_solve") == "true";
  s.quiet = raw.quiet;
  s.out = raw.out;
  std::map<std::string, std::string> typed;  // flag -> text, for unparsable numbers
  auto num = [&](const char* key, double& v) {
    const auto p = parse_double(text(key));
    v = p ? *p : std::nan("");
    typed[scene_field_by_key(key)->flag] = text(key);
  };
  auto integer = [&](const char* key, int& v) {
    const auto p = parse_int(text(key));
    v = p ? *p : -1000000;
    typed[scene_field_by_key(key)->flag] = text(key);
  };
  num("size_ratio", s.size_ratio);
  num("ca", s.ca);
  num("skalak_c", s.skalak_c);
  num("t_end", s.t_end);
  num("dt", s.dt);
  num("entrance_b", s.entrance_b);
  num("steady_tol", s.steady_tol);
  num("wall_mesh", s.wall_mesh);
  integer("mesh", s.mesh);
  integer("threads", s.threads);
  if (auto e = common::validate(s)) {
    if (typed.count(e->parameter)) e->value = typed[e->parameter];
    return e;
  }
  return std::nullopt;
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

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) items.push_back(item);
  return items;
}

std::optional<std::vector<std::string>> strict_list(const std::string& text) {
  if (text.empty() || text.back() == ',') return std::nullopt;
  std::vector<std::string> items = split_list(text);
  for (const std::string& item : items)
    if (item.empty()) return std::nullopt;
  return items;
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

std::string choose_out(const CLI::App& app, const std::string& given, const fs::path& fallback,
                       fs::path& out) {
  if (app.count("--out") > 0 && given.empty())
    return "--out: \"\" is not allowed; allowed: a folder name (leave --out out for the default)";
  out = app.count("--out") > 0 ? fs::path(given) : fallback;
  return out_problem(out);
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

std::string exact_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

// Every scene field that changes a result, as (flag, exact text).
std::vector<std::pair<std::string, std::string>> result_keys(const common::Scene& s) {
  const auto n = [](double v) { return exact_number(v); };
  return {{"--model", std::string(common::name(s.model))},
          {"--pore", std::string(common::name(s.pore))},
          {"--scene", std::string(common::name(s.scene))},
          {"--size-ratio", n(s.size_ratio)},
          {"--ca", n(s.ca)},
          {"--law", std::string(common::name(s.law))},
          {"--skalak-c", n(s.skalak_c)},
          {"--membrane", std::string(common::name(s.membrane))},
          {"--mesh", std::to_string(s.mesh)},
          {"--t-end", n(s.t_end)},
          {"--dt", n(s.dt)},
          {"--entrance-b", n(s.entrance_b)},
          {"--steady-criterion", std::string(common::name(s.steady_criterion))},
          {"--steady-tol", n(s.steady_tol)},
          {"--wall-mesh", n(s.wall_mesh)},
          {"--steady", s.steady_solve ? "true" : "false"}};
}

}  // namespace

std::string scene_difference(const common::Scene& found, const common::Scene& wanted) {
  const auto f = result_keys(found), w = result_keys(wanted);
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f[k].second != w[k].second) return f[k].first + " " + f[k].second + ", not " + w[k].second;
  return "";
}

std::optional<common::Scene> folder_scene(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / "case.toml", ec)) return std::nullopt;
  RawScene raw;
  std::set<std::string> keys;
  if (read_case_file(dir / "case.toml", raw, keys)) return std::nullopt;
  common::Scene s;
  if (to_scene(raw, s)) return std::nullopt;
  return s;
}

std::string out_problem(const std::filesystem::path& out) {
  const std::string why = common::check_output_dir(out);
  return why.empty() ? why
                     : "--out: " + out.string() + " is not allowed; allowed: a writable folder (" +
                           why + ")";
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

}  // namespace capsule::compare
