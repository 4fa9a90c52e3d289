#pragma once
// Subcommands of the capsule program other than `run`, each in its own file.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/scene.hpp"

namespace capsule::compare {

/// Resolves --model auto in place (DESIGN section 9: the axisymmetric model wherever the
/// scene is axisymmetric) and returns why; empty when the model was given.
std::string resolve_model(common::Scene& s);

struct CamaxOptions {
  double tol = 0.02;    // relative width of the final bracket
  double growth = 1.5;  // bracketing factor per probe while one side is missing
  std::optional<std::pair<double, double>> first_pair;  // else (Ca, growth Ca)
  bool continuation = false;  // axisym: also the fold of the steady branch
};

/// Brackets Ca_max by bisection on the outcome of runs kept in out/probes/ (and starts
/// from the outcomes already there); with `continuation` (axisymmetric model) also finds
/// the fold of the steady branch (axisym/steady.hpp). Writes and returns camax.json.
nlohmann::json camax_search(const common::Scene& base, const CamaxOptions& o,
                            const std::filesystem::path& out);
int camax_command(const common::Scene& base, const CamaxOptions& o,
                  const std::filesystem::path& out);

/// Ca_max of both models over a list of size ratios (axisym at level 3, 3D at each of
/// `levels`), each search in out/a<ratio>/<model>/; the table (camax.csv, camax.{png,pdf})
/// gathers every search found in out, so that tables can be filled in several calls.
int camax_table_command(const common::Scene& base, const std::vector<double>& ratios,
                        const std::vector<int>& levels, double tol,
                        const std::filesystem::path& out);

/// Failure studies (DESIGN section 11, issue 4 item 7): "stability" (largest stable fixed
/// step against Ca and mesh level, eq. 2.17), "film" (thin-film limit in a/R), "folds"
/// (wavelength of the 3D hoop-tension oscillation against the mesh level).
int study_command(const std::string& name, bool quick, const std::filesystem::path& out);

/// `study convergence` (study_convergence.cpp): the 3D model at levels 2, 3, 4 and a finer
/// wall against axisym level 4 (quick: 3D levels 1, 2 against axisym level 3 at
/// a/R = 0.8, Ca = 0.02).
int convergence_study(bool quick, const std::filesystem::path& out);

/// Runs both models on the circular-pore scene of `base` (axisym at level 3, 3D at
/// base.mesh); writes axisym/, threed/, comparison.json and the figures into out.
int compare_command(const common::Scene& base, const std::filesystem::path& out);

/// The 3D model on the scene of `base` in the circular and the square pore (pores.cpp):
/// circle/, square/, pores.json and pores.{png,pdf} into out.
int pores_command(const common::Scene& base, const std::filesystem::path& out);

/// compare --databases: figures 11 and 12 and the statements of sections 4.1-4.3 from a
/// square-pore and a circular-pore database.csv of capsule sweep, at a/ell = a for fig. 11.
int databases_command(const std::filesystem::path& square_file,
                      const std::filesystem::path& circle_file, double a,
                      const std::filesystem::path& out);

/// Both models over the list `cas` (one `program run` process per case, `jobs` at a
/// time; finished cases are kept); writes chart.csv and chart.{png,pdf} into out.
int chart_command(const std::string& program, const common::Scene& base,
                  const std::vector<double>& cas, int jobs, const std::filesystem::path& out);

/// `capsule sweep` (sweep.cpp): the scene `base` over the grid ratios x cas, each case a run
/// folder in out/cases; run locally (`jobs` at once) or, with `slurm`, written as a Slurm
/// job array of the cases not finished (and submitted unless `submit` is false); then the
/// cases found are collected into out/database.csv, status.csv and README.md.
struct SweepOptions {
  common::Scene base;
  std::vector<double> ratios, cas;
  int jobs = 2;
  bool slurm = false, submit = true, collect_only = false;
  std::string slurm_options;  // extra sbatch options, e.g. "--partition=short"
};
int sweep_command(const std::string& program, const SweepOptions& o,
                  const std::filesystem::path& out);
/// `sweep --collect`: database.csv, status.csv and README.md from the folders in out.
int sweep_collect(const std::filesystem::path& out);
/// One Slurm array task: the case in `dir` from its input.toml.
int sweep_task(const std::string& program, const std::filesystem::path& dir);

/// Prints the performance table of DESIGN section 11.
int bench_command(bool quick, const std::string& part = "all");

/// One line on stderr and exit status 2 (DESIGN section 9).
int input_error(const std::string& command, const std::string& message);

}  // namespace capsule::compare
