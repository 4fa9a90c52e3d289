#include "compare/cases/scene_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

#include "common/run/io.hpp"
#include "compare/cases/case_file.hpp"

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
       "0 = by --mesh (0.2, 0.2, 0.14, 0.1, 0.07)"},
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

std::string out_problem(const std::filesystem::path& out, const OutKind* kind,
                        const std::string& flag) {
  std::error_code ec;
  if (fs::is_symlink(out, ec) && !fs::exists(out, ec))
    return flag + ": " + out.string() +
           " is not allowed; allowed: a folder (it is a symbolic "
           "link to " +
           fs::read_symlink(out, ec).string() + ", which does not exist)";
  const std::string why = common::check_output_dir(out);
  if (!why.empty())
    return flag + ": " + out.string() + " is not allowed; allowed: a writable folder (" + why + ")";
  if (!kind || !fs::is_directory(out, ec)) return "";
  for (const std::string& m : kind->markers)
    if (fs::exists(out / m, ec)) return "";
  std::vector<std::string> foreign;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (std::find(kind->also.begin(), kind->also.end(), name) == kind->also.end())
      foreign.push_back(name);
  }
  if (foreign.empty()) return "";
  std::sort(foreign.begin(), foreign.end());
  std::string list;
  for (std::size_t i = 0; i < foreign.size() && i < 3; ++i) list += (i ? ", " : "") + foreign[i];
  if (foreign.size() > 3) list += ", ... (" + std::to_string(foreign.size()) + " entries)";
  return flag + ": " + out.string() + " is not allowed; allowed: a new or empty folder, or " +
         kind->what + " (it holds " + list + " and no " + kind->markers.front() + ")";
}

std::string resolve_model(common::Scene& s) {
  using common::ModelKind;
  if (s.model != ModelKind::Auto) return "";
  if (s.scene == common::SceneKind::Shear) {
    s.model = ModelKind::ThreeD;
    return "auto: simple shear is not axisymmetric";
  }
  if (s.pore == common::PoreKind::Square) {
    s.model = ModelKind::ThreeD;
    return "auto: a square pore is not axisymmetric";
  }
  s.model = ModelKind::Axisym;
  const bool extension = s.scene == common::SceneKind::Extension;
  return "auto: " + std::string(common::name(s.scene)) +
         (extension ? " flow" : " scene with a circular pore") +
         " and a centred capsule are axisymmetric";
}

}  // namespace capsule::compare
