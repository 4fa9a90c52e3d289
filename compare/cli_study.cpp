// capsule study NAME: where the methods fail, measured (stability of an explicit step,
// eq. 2.17; the thin-film limit; the 3D hoop-tension folds; 3D convergence against axisym).
//
// Sample run:
//   capsule study stability --quick --out runs/stability

#include "compare/cli.hpp"
#include "compare/commands.hpp"

namespace capsule::compare {

namespace {

class StudyCommand final : public Subcommand {
 public:
  explicit StudyCommand(CLI::App& parent) {
    app = parent.add_subcommand(
        "study",
        "where the methods fail: stability (eq. 2.17), film (thin-film limit), folds; "
        "convergence (3D against axisym under mesh refinement)");
    app->add_option("NAME", name_, "stability | film | folds | convergence")
        ->required()
        ->type_name("NAME");
    app->add_flag("--quick", quick_, "coarse meshes only (minutes, not an hour)");
    app->add_option("--out", out_, "output folder (default runs/<timestamp>-study-NAME)")
        ->type_name("FOLDER");
  }

  int execute() override {
    if (name_ != "stability" && name_ != "film" && name_ != "folds" && name_ != "convergence")
      return input_error("study", "NAME: " + name_ +
                                      " is not allowed; allowed: stability, film, folds, "
                                      "convergence");
    std::filesystem::path out;
    if (const std::string e = choose_out(*app, out_, default_out("study-" + name_), out);
        !e.empty())
      return input_error("study", e);
    return study_command(name_, quick_, out);
  }

 private:
  std::string name_, out_;
  bool quick_ = false;
};

}  // namespace

std::unique_ptr<Subcommand> add_study(CLI::App& parent) {
  return std::make_unique<StudyCommand>(parent);
}

}  // namespace capsule::compare
