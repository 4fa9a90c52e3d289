#include "compare/cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "compare/commands.hpp"

#include "common/io.hpp"

namespace capsule::compare {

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
      {"mesh", "--mesh", ValueKind::Integer, "3",
       "resolution level 1..5 (axisym: 8 * 2^level meridian elements; 3D: icosahedron "
       "subdivisions)"},
      {"t_end", "--t-end", ValueKind::Number, "40", "end time in ell / V, in (0, 10000]"},
      {"dt", "--dt", ValueKind::Number, "0",
       "fixed time step in ell / V (explicit RK), in (0, 1]; 0 = adaptive BDF"},
      {"threads", "--threads", ValueKind::Integer, "1", "OpenMP threads (3D), 1..256"},
      {"entrance_b", "--entrance-b", ValueKind::Number, "2",
       "entrance hyperboloid r^2 = 1 + z^2 / b^2, b in (0.2, 20]"},
      {"steady_tol", "--steady-tol", ValueKind::Number, "5e-4",
       "steady when the area varies by less than this fraction of 4 pi a^2 over tV/ell = 1, "
       "in (0, 0.1]"},
      {"wall_mesh", "--wall-mesh", ValueKind::Number, "0",
       "3D wall element size over the central 4 ell in ell (ends 1.6x), in [0.03, 0.5]; "
       "0 = by --mesh (0.35, 0.2, 0.14, 0.1, 0.07)"},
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
    app->add_option(f.flag, raw.values[f.key], f.help)->capture_default_str();
  }
  app->add_option("--out", raw.out, "output folder (default runs/<timestamp>-<case>)");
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
  s.model = *model, s.pore = *pore, s.scene = *scene, s.law = *law;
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
  std::fprintf(stderr, "capsule %s: %s\n", command.c_str(), line.c_str());
  return 2;
}

}  // namespace capsule::compare
