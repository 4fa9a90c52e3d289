// Validation of one case at the edge (STYLE rule 12). Parameter names are the CLI flags so
// that the one-line message tells the user what to change.

#include "common/scene.hpp"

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

bool one_of(const std::string& v, std::initializer_list<std::string_view> names) {
  for (std::string_view n : names)
    if (v == n) return true;
  return false;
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

// The persisted fields (all but the output folder and --quiet), listed once for both ways.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Scene, model, pore, scene, law, skalak_c, size_ratio, ca, mesh,
                                   t_end, dt, threads, entrance_b, steady_tol, wall_mesh)

std::string scene_to_json(const Scene& s) {
  return nlohmann::json(s).dump();
}

std::optional<Scene> scene_from_json(const std::string& text) {
  try {
    return nlohmann::json::parse(text).get<Scene>();
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::string ValidationError::message() const {
  return parameter + ": " + value + " is not allowed; allowed: " + allowed;
}

std::optional<ValidationError> validate(const Scene& s) {
  using E = ValidationError;
  if (!one_of(s.model, {"axisym", "3d", "auto"})) return E{"--model", s.model, "axisym, 3d, auto"};
  if (!one_of(s.pore, {"circle", "square"})) return E{"--pore", s.pore, "circle, square"};
  if (!one_of(s.scene, {"pore", "entrance", "shear", "extension"}))
    return E{"--scene", s.scene, "pore, entrance, shear, extension"};
  if (!one_of(s.law, {"neo-hookean", "skalak"})) return E{"--law", s.law, "neo-hookean, skalak"};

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
  if (!in_open_closed(s.steady_tol, 0.0, 0.1))
    return E{"--steady-tol", format_value(s.steady_tol), "a number in (0, 0.1]"};

  // Combinations a model cannot run.
  if (s.pore == "square" && s.model == "axisym")
    return E{"--pore", s.pore,
             "circle (the axisymmetric model has no square pore; use --model 3d)"};
  if (s.pore == "square" && s.scene == "entrance")
    return E{"--pore", s.pore, "circle (the entrance scene is a hyperboloid of revolution)"};
  if (s.scene == "shear" && s.model == "axisym")
    return E{"--scene", s.scene,
             "pore, entrance, extension (shear is not axisymmetric; use --model 3d)"};
  if (s.scene == "entrance" && s.model == "3d")
    return E{"--scene", s.scene,
             "pore, shear, extension (the 3D model has no entrance scene; use --model axisym)"};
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
