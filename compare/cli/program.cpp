// The capsule program's parsing and dispatch (DESIGN section 9); each subcommand lives in its
// own file (cli_run.cpp, cli_camax.cpp, cli_compare.cpp, cli_study.cpp, cli_sweep.cpp,
// cli_infer.cpp, cli_tools.cpp, cli_report.cpp).
//
// Exit status: 0 when a run finished (whatever its outcome), 2 for invalid input (one
// line on stderr naming the parameter, the value and what is allowed; nothing written),
// 1 for an internal error.

#include <signal.h>

#include <cstdio>
#include <filesystem>

#include "common/physics/scene.hpp"
#include "common/run/interrupt.hpp"
#include "common/run/version.hpp"
#include "compare/cli/cli.hpp"

namespace {

using namespace capsule::compare;

// The subcommand being parsed ("" before one is named).
CLI::App* parsed_sub(CLI::App& app) {
  const auto subs = app.get_subcommands();
  return subs.empty() ? nullptr : subs[0];
}

std::string parsed_name(CLI::App& app) {
  const CLI::App* sub = parsed_sub(app);
  return sub ? sub->get_name() : "";
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : " ") + i;
  return s;
}

// CLI11's messages rewritten into the contract of DESIGN section 9, "<parameter>: <value>
// is not allowed; allowed: <what>", so that every refusal names what may be given instead.
std::string parse_problem(CLI::App& app, const CLI::ParseError& e) {
  CLI::App* sub = parsed_sub(app);
  std::string subcommands;
  for (const CLI::App* c :
       static_cast<const CLI::App&>(app).get_subcommands([](const CLI::App*) { return true; }))
    subcommands += (subcommands.empty() ? "" : ", ") + c->get_name();
  if (!sub) {
    const std::vector<std::string> extra = app.remaining();
    return "subcommand: " + (extra.empty() ? std::string("none") : extra.front()) +
           " is not allowed; allowed: " + subcommands;
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    std::vector<std::string> extra = sub->remaining();
    if (extra.empty()) extra = app.remaining();
    std::string options;
    for (const CLI::Option* o : sub->get_options())
      if (!o->get_name().empty() && o->get_name() != "--help")
        options += (options.empty() ? "" : ", ") + o->get_name();
    return "option: " + (extra.empty() ? std::string(e.what()) : joined(extra)) +
           " is not allowed; allowed: " + options + " (see capsule " + sub->get_name() + " --help)";
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e)) {
    // CLI11's own text names no allowed value: name the integer option by its flag.
    for (const CLI::Option* o : sub->get_options())
      if (o->count() > 0 && !o->get_lnames().empty() && o->get_type_name() == "INTEGER")
        for (const std::string& r : o->results())
          if (!capsule::common::parse_int(r))
            return "--" + o->get_lnames().front() + ": " + r +
                   " is not allowed; allowed: an integer";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    // "At Most 1 required but received 2": an option given twice.
    for (const CLI::Option* o : sub->get_options())
      if (o->get_expected_max() == 1 && o->count() > 1)
        return o->get_name() + ": given " + std::to_string(o->count()) +
               " times is not allowed; allowed: once";
  }
  return e.what();
}

}  // namespace

namespace capsule::compare {

int run_program(int argc, char** argv) {
  CLI::App app{
      "capsule-pore: an elastic capsule flowing through a pore (axisymmetric and 3D models)."
      "\nUnits: lengths in ell (tube radius R or square half-side), velocities in the "
      "mean velocity V, time in ell / V, tensions in G_s."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "capsule " + capsule::common::version_string());
  // Chart and sweep cases run as processes of this program.
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string program = ec ? std::string(argv[0]) : self.string();
  const std::unique_ptr<Subcommand> commands[] = {add_run(app),
                                                  add_camax(app),
                                                  add_compare(app, program),
                                                  add_study(app, program),
                                                  add_plot(app),
                                                  add_bench(app),
                                                  add_sweep(app, program),
                                                  add_infer(app),
                                                  add_report(app, program)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    return input_error(parsed_name(app), parse_problem(app, e));
  }
  // CLI11 turns an empty value of a number option into 0 (a default): refused instead.
  if (CLI::App* sub = parsed_sub(app))
    for (const CLI::Option* o : sub->get_options()) {
      const std::string type = o->get_type_name();
      if (o->count() == 0 || (type != "INTEGER" && type != "NUMBER" && type != "SECONDS")) continue;
      for (const std::string& r : o->results())
        if (r.empty())
          return input_error(sub->get_name(), o->get_name() + ": \"\" is not allowed; allowed: " +
                                                  (type == "INTEGER" ? "an integer" : "a number"));
    }
  common::install_interrupt_handlers();
  try {
    for (const auto& c : commands)
      if (c->app->parsed()) {
        const int status = c->execute();
        // A command stopped by a signal says so once (run says more itself) and exits 128 + it.
        if (const int sig = common::interrupt_signal(); sig != 0 && status < 128) {
          std::fprintf(stderr,
                       "capsule %s: interrupted by %s; finished cases and checkpoints are kept, "
                       "the same command goes on from them\n",
                       c->app->get_name().c_str(), sig == SIGINT ? "SIGINT" : "SIGTERM");
          return 128 + sig;
        }
        return status;
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "capsule: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace capsule::compare
