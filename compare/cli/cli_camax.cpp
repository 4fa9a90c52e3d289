// capsule camax: brackets Ca_max by bisection on run outcomes (DESIGN section 8), and with
// --continuation also finds it as the fold of the steady branch (either model).
//
// Sample run:
//   capsule camax --size-ratio 1.1 --tol 0.02 --continuation --out runs/camax

#include "compare/camax/camax.hpp"
#include "compare/cli/cli.hpp"

namespace capsule::compare {

namespace {

class CamaxCommand final : public Subcommand {
 public:
  explicit CamaxCommand(CLI::App& parent) {
    app = parent.add_subcommand("camax", "bracket Ca_max by bisection on the outcome");
    add_scene_options(app, raw_);
    app->add_option("--tol", tol_, "relative width of the final bracket, in (0, 0.5)")
        ->capture_default_str()
        ->type_name("NUMBER");
    app->add_option("--bracket", bracket_,
                    "first two probes LO,HI with 0 < LO < HI <= 10 (default: --ca and 1.5 x "
                    "--ca); runs already in OUT/probes count first")
        ->type_name("LO,HI");
    app->add_flag("--continuation", continuation_,
                  "also locate Ca_max as the fold of the steady branch (Newton, "
                  "pseudo-arclength; axisym level 3: about 1 min; 3D level 2: minutes)");
  }

  int execute() override {
    // Probes run one thread each (two at once); --threads would be ignored.
    std::vector<std::string> used;
    for (const CLI::Option* o : app->get_options())
      if (o->get_name() != "--threads" && o->get_name() != "--steady")
        used.push_back(o->get_name());
    if (const std::string e = unused_option(*app, used, "camax"); !e.empty())
      return input_error("camax", e);
    common::Scene s;
    if (const auto err = to_scene(raw_, s)) return input_error("camax", err->message());
    const auto t = common::parse_double(tol_);
    if (!t || *t <= 0.0 || *t >= 0.5)
      return input_error("camax",
                         "--tol: " + tol_ + " is not allowed; allowed: a number in (0, 0.5)");
    CamaxOptions o;
    o.tol = *t;
    o.continuation = continuation_;
    if (app->count("--bracket") > 0) {
      const auto items = strict_list(bracket_);
      const auto a = items && items->size() == 2 ? common::parse_double((*items)[0]) : std::nullopt;
      const auto b = items && items->size() == 2 ? common::parse_double((*items)[1]) : std::nullopt;
      if (!a || !b || *a <= 0.0 || *b <= *a || *b > 10.0)
        return input_error("camax", "--bracket: \"" + bracket_ +
                                        "\" is not allowed; allowed: LO,HI with 0 < LO < HI <= 10");
      o.first_pair = {{*a, *b}};
    }
    std::filesystem::path out;
    if (const std::string e = choose_out(*app, s.out, default_out("camax", s), out,
                                         {"a camax folder", {"camax.json", "probes"}, {}});
        !e.empty())
      return input_error("camax", e);
    return exit_status([&] { return camax_command(s, o, out); });
  }

 private:
  RawScene raw_;
  std::string tol_ = "0.02", bracket_;
  bool continuation_ = false;
};

}  // namespace

std::unique_ptr<Subcommand> add_camax(CLI::App& parent) {
  return std::make_unique<CamaxCommand>(parent);
}

}  // namespace capsule::compare
