// capsule: the command-line program of capsule-pore (DESIGN section 9). Each subcommand
// lives in its own file (cli_run.cpp, cli_camax.cpp, cli_compare.cpp, cli_study.cpp,
// cli_tools.cpp); this file parses and dispatches.
//
// Sample runs:
//   capsule run --model axisym --pore circle --scene pore --size-ratio 1.1 --ca 0.05
//   capsule compare --out runs/reference
//   capsule bench
//
// Exit status: 0 when a run finished (whatever its outcome), 2 for invalid input (one
// line on stderr naming the parameter, the value and what is allowed; nothing written),
// 1 for an internal error.

#include <cstdio>
#include <filesystem>

#include "compare/cli.hpp"
#include "compare/commands.hpp"

int main(int argc, char** argv) {
  using namespace capsule::compare;
  CLI::App app{
      "capsule-pore: an elastic capsule flowing through a pore (axisymmetric and 3D models)."
      "\nUnits: lengths in ell (tube radius R or square half-side), velocities in the "
      "mean velocity V, time in ell / V, tensions in G_s."};
  app.require_subcommand(1);
  // Chart cases run as processes of this program.
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string program = ec ? std::string(argv[0]) : self.string();
  const std::unique_ptr<Subcommand> commands[] = {
      add_run(app),   add_camax(app), add_compare(app, program),
      add_study(app), add_plot(app),  add_bench(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::string what = e.what();
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    return input_error(app.get_subcommands().empty() ? "" : app.get_subcommands()[0]->get_name(),
                       what);
  }
  try {
    for (const auto& c : commands)
      if (c->app->parsed()) return c->execute();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "capsule: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
