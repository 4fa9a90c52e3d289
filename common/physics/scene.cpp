// Validation of one case at the edge (STYLE rule 12). Parameter names are the CLI flags so
// that the one-line message tells the user what to change.

#include "common/physics/scene.hpp"

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <system_error>

namespace capsule::common {

namespace {

std::string format_value(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// The one table per enum of the names users type.
template <class E>
using Names = std::initializer_list<std::pair<E, std::string_view>>;
const Names<ModelKind> kModels = {
    {ModelKind::Axisym, "axisym"}, {ModelKind::ThreeD, "3d"}, {ModelKind::Auto, "auto"}};
const Names<PoreKind> kPores = {{PoreKind::Circle, "circle"}, {PoreKind::Square, "square"}};
const Names<SceneKind> kScenes = {{SceneKind::Pore, "pore"},
                                  {SceneKind::Entrance, "entrance"},
                                  {SceneKind::Shear, "shear"},
                                  {SceneKind::Extension, "extension"}};
const Names<LawKind> kLaws = {{LawKind::NeoHookean, "neo-hookean"}, {LawKind::Skalak, "skalak"}};
const Names<MembraneKind> kMembranes = {{MembraneKind::Plain, "plain"},
                                        {MembraneKind::TensionField, "tension-field"}};
const Names<SteadyCriterion> kSteady = {{SteadyCriterion::Shape, "shape"},
                                        {SteadyCriterion::Area, "area"}};

template <class E>
std::string_view name_in(Names<E> names, E e) {
  for (const auto& [v, n] : names)
    if (v == e) return n;
  return "?";
}
template <class E>
std::optional<E> parse_in(Names<E> names, std::string_view text) {
  for (const auto& [v, n] : names)
    if (n == text) return v;
  return std::nullopt;
}

// Finite and in (lo, hi].
bool in_open_closed(double v, double lo, double hi) {
  return std::isfinite(v) && v > lo && v <= hi;
}

// Drops one leading '+', which from_chars does not accept, unless a sign follows it.
std::string_view strip_plus(std::string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '+' && s[1] != '-') s.remove_prefix(1);
  return s;
}

}  // namespace

std::string_view name(ModelKind m) {
  return name_in(kModels, m);
}
std::string_view name(PoreKind p) {
  return name_in(kPores, p);
}
std::string_view name(SceneKind s) {
  return name_in(kScenes, s);
}
std::string_view name(LawKind l) {
  return name_in(kLaws, l);
}
std::string_view name(MembraneKind m) {
  return name_in(kMembranes, m);
}
std::string_view name(SteadyCriterion c) {
  return name_in(kSteady, c);
}
std::optional<ModelKind> parse_model(std::string_view text) {
  return parse_in(kModels, text);
}
std::optional<PoreKind> parse_pore(std::string_view text) {
  return parse_in(kPores, text);
}
std::optional<SceneKind> parse_scene(std::string_view text) {
  return parse_in(kScenes, text);
}
std::optional<LawKind> parse_law(std::string_view text) {
  return parse_in(kLaws, text);
}

std::optional<MembraneKind> parse_membrane(std::string_view text) {
  return parse_in(kMembranes, text);
}

std::optional<SteadyCriterion> parse_steady_criterion(std::string_view text) {
  return parse_in(kSteady, text);
}

// In JSON (checkpoints) the enums are their names, as on the command line; an unknown name
// is an error (nlohmann's enum macro would silently take the first value).
template <class E>
E parsed_or_throw(std::optional<E> e, const nlohmann::json& j) {
  if (!e) throw nlohmann::json::other_error::create(501, "unknown name " + j.dump(), &j);
  return *e;
}
void to_json(nlohmann::json& j, ModelKind e) {
  j = name(e);
}
void to_json(nlohmann::json& j, PoreKind e) {
  j = name(e);
}
void to_json(nlohmann::json& j, SceneKind e) {
  j = name(e);
}
void to_json(nlohmann::json& j, LawKind e) {
  j = name(e);
}
void from_json(const nlohmann::json& j, ModelKind& e) {
  e = parsed_or_throw(parse_model(j.get<std::string>()), j);
}
void from_json(const nlohmann::json& j, PoreKind& e) {
  e = parsed_or_throw(parse_pore(j.get<std::string>()), j);
}
void from_json(const nlohmann::json& j, SceneKind& e) {
  e = parsed_or_throw(parse_scene(j.get<std::string>()), j);
}
void from_json(const nlohmann::json& j, LawKind& e) {
  e = parsed_or_throw(parse_law(j.get<std::string>()), j);
}
void to_json(nlohmann::json& j, MembraneKind e) {
  j = name(e);
}
void from_json(const nlohmann::json& j, MembraneKind& e) {
  e = parsed_or_throw(parse_membrane(j.get<std::string>()), j);
}
void to_json(nlohmann::json& j, SteadyCriterion e) {
  j = name(e);
}
void from_json(const nlohmann::json& j, SteadyCriterion& e) {
  e = parsed_or_throw(parse_steady_criterion(j.get<std::string>()), j);
}

// The persisted fields (all but the output folder and --quiet), listed once for both ways.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Scene, model, pore, scene, law, skalak_c, membrane, size_ratio,
                                   ca, mesh, t_end, dt, threads, entrance_b, steady_criterion,
                                   steady_tol, wall_mesh, steady_solve)

std::string scene_to_json(const Scene& s) {
  return nlohmann::json(s).dump();
}

std::optional<Scene> scene_from_json(const std::string& text) {
  try {
    nlohmann::json j = nlohmann::json::parse(text);
    // Checkpoints written before the membrane choice existed were all of the plain one.
    if (j.is_object() && !j.contains("membrane")) j["membrane"] = name(MembraneKind::Plain);
    return j.get<Scene>();
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

double steady_tolerance(const Scene& s) {
  if (s.steady_tol > 0.0) return s.steady_tol;
  if (s.steady_criterion == SteadyCriterion::Area) return kPaperAreaTolerance;
  // In the entrance scene the capsule moves over the discrete wall (lab frame), and the
  // thinner the film the higher the floor of the residual: above kShapeTolerance already at
  // a/R = 1.1, Ca = 0.05.
  return s.scene == SceneKind::Entrance ? 1e-3 : kShapeTolerance;
}

std::string ValidationError::message() const {
  return parameter + ": " + value + " is not allowed; allowed: " + allowed;
}

std::optional<ValidationError> validate(const Scene& s) {
  using E = ValidationError;
  if (!in_open_closed(s.size_ratio, 0.0, 1.5))
    return E{"--size-ratio", format_value(s.size_ratio), "a number in (0, 1.5]"};
  if (!in_open_closed(s.ca, 0.0, 10.0)) return E{"--ca", format_value(s.ca), "a number in (0, 10]"};
  if (!in_open_closed(s.skalak_c, 0.0, 100.0))
    return E{"--skalak-c", format_value(s.skalak_c), "a number in (0, 100]"};
  if (s.mesh < 1 || s.mesh > 5) return E{"--mesh", std::to_string(s.mesh), "an integer in 1..5"};
  if (!in_open_closed(s.t_end, 0.0, 1e4))
    return E{"--t-end", format_value(s.t_end), "a number in (0, 10000]"};
  if (!(s.dt == 0.0 || in_open_closed(s.dt, 0.0, 1.0)))
    return E{"--dt", format_value(s.dt), "0 (adaptive) or a number in (0, 1]"};
  if (s.threads < 1 || s.threads > 256)
    return E{"--threads", std::to_string(s.threads), "an integer in 1..256"};
  if (!in_open_closed(s.entrance_b, 0.2, 20.0))
    return E{"--entrance-b", format_value(s.entrance_b), "a number in (0.2, 20]"};
  if (!(s.wall_mesh == 0.0 ||
        (std::isfinite(s.wall_mesh) && s.wall_mesh >= 0.03 && s.wall_mesh <= 0.5)))
    return E{"--wall-mesh", format_value(s.wall_mesh),
             "0 (by mesh level) or a number in [0.03, 0.5]"};
  if (!(s.steady_tol == 0.0 || in_open_closed(s.steady_tol, 0.0, 0.1)))
    return E{"--steady-tol", format_value(s.steady_tol),
             "0 (the criterion's default) or a number in (0, 0.1]"};

  // Combinations a model cannot run.
  const bool square = s.pore == PoreKind::Square;
  if (square && s.model == ModelKind::Axisym)
    return E{"--pore", "square",
             "circle (the axisymmetric model has no square pore; use --model 3d)"};
  if (square && s.scene == SceneKind::Entrance)
    return E{"--pore", "square", "circle (the entrance scene is a hyperboloid of revolution)"};
  if (s.scene == SceneKind::Shear && s.model == ModelKind::Axisym)
    return E{"--scene", "shear",
             "pore, entrance, extension (shear is not axisymmetric; use --model 3d)"};
  if (s.scene == SceneKind::Entrance && s.model == ModelKind::ThreeD)
    return E{"--scene", "entrance",
             "pore, shear, extension (the 3D model has no entrance scene; use --model axisym)"};
  if (s.steady_solve && s.scene != SceneKind::Pore)
    return E{"--scene", std::string(name(s.scene)),
             "pore (--steady solves the pore scene; the others are time-stepped)"};
  // --steady verifies its solution by a time-stepped window (1 time unit) and three samples.
  if (s.steady_solve && s.t_end < 1.3)
    return E{"--t-end", format_value(s.t_end),
             "a number in [1.3, 10000] with --steady (its verification run takes 1.3 ell / V)"};
  if (s.steady_solve && s.dt > 0.0)
    return E{"--dt", format_value(s.dt), "0 (--steady verifies its solution by adaptive BDF)"};
  return std::nullopt;
}

std::optional<double> parse_double(const std::string& text) {
  const std::string_view s = strip_plus(text);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::optional<int> parse_int(const std::string& text) {
  const std::string_view s = strip_plus(text);
  int v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace capsule::common
