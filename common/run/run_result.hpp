#pragma once
// What one run of either model produces; written by write_run (run_output.cpp) into the
// files of DESIGN section 9.

#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/physics/outcome.hpp"
#include "common/physics/profile.hpp"
#include "common/physics/scene.hpp"
#include "common/run/io.hpp"
#include "common/solvers/steady_solve.hpp"

namespace capsule::common {

struct History {
  std::vector<double> t, area, volume, length, axial_length, velocity, pressure_drop;
  /// The shape residual: the largest normal velocity of the membrane in the capsule's frame,
  /// over V (the steady criterion `shape`, DESIGN section 8).
  std::vector<double> normal_velocity;
  /// Column names in history.csv, result.h5 and checkpoint.h5, in the order of columns().
  static constexpr std::array<const char*, 8> names = {"t",
                                                       "area",
                                                       "volume",
                                                       "length",
                                                       "axial_length",
                                                       "velocity",
                                                       "extra_pressure_drop",
                                                       "normal_velocity"};
  std::array<std::vector<double>*, 8> columns() {
    return {&t,        &area,          &volume,         &length, &axial_length,
            &velocity, &pressure_drop, &normal_velocity};
  }
  std::array<const std::vector<double>*, 8> columns() const {
    return {&t,        &area,          &volume,         &length, &axial_length,
            &velocity, &pressure_drop, &normal_velocity};
  }
  void clear() { *this = History{}; }
};

/// 3D: where the plain membrane is hoop-compressed it buckles at the mesh scale (no bending
/// stiffness): the folds found there, reported instead of passing the folded shape off as
/// the (unique) steady one.
struct FoldReport {
  /// Compression zones at least an element edge wide, z from the centroid, in ell.
  std::vector<Interval> zone_z;
  /// RMS of the cross-section radius about its mean, at the middle of the widest zone (in
  /// ell; NaN in shear and in the square pore, where the section is not a circle).
  double cross_section_rms = NAN;
  double at_z = NAN;
};

/// What `--steady` reports in summary.json ("steady_solve").
struct SteadySolveReport {
  SteadySolveResult solve;
  std::string first_guess;  // where the solve started
  /// Verification: a BDF run from the solution, perturbed along the least stable mode by
  /// `perturbation` (max node displacement, ell), must be steady by the run's criterion.
  double perturbation = 0;
  std::string verification;         // "steady", or the outcome it ended with, or "not run"
  std::string verification_method;  // what verified it (or why nothing did)
  double verification_residual = NAN;
  double verification_displacement = NAN;  // max |y(end) - y*| over the state
  /// Its cost: model Jacobians evaluated (besides the solve's last one, handed over), LUs,
  /// seconds.
  long verification_jacobians = 0, verification_factorizations = 0;
  double verification_seconds = NAN;
  bool stable = false;
  /// Above this rightmost eigenvalue (in V / ell) the state is an unstable equilibrium.
  /// Between 0 and it the state is `marginal`: such a mode (e-folding over more than
  /// 1 / threshold time units) does not move the shape by the run's criterion within its
  /// window, and its sign is within the discretisation error (the slow pair of 3D a/R 0.8,
  /// Ca 0.02 changes sign between mesh levels 2 and 3): the verification run decides.
  double stability_threshold = 0;
  bool marginal = false;
};

/// The check of a time-stepped steady verdict (summary.json "steady_check"): the steady solve
/// of common/solvers/steady_solve.hpp from the state the shape criterion accepted. The
/// criterion bounds the rate of change; the solve's fixed point, linearly stable and near the
/// state, bounds the change still to come (RunControl::confirm_steady).
struct SteadyCheck {
  bool confirmed = false;
  double t = NAN;          // the checked state's time
  double residual = NAN;   // max |G| the solve reached, in V
  double rightmost = NAN;  // rightmost eigenvalue at the solution, V / ell (NaN: not computed)
  /// The fixed point's L, L_a and v relative to the state's: the change still to come.
  double change_length = NAN, change_axial_length = NAN, change_velocity = NAN;
  double allowed_change = NAN;   // the largest |change| confirmed
  std::string note;              // why not confirmed, or what confirmed it
  std::vector<double> solution;  // the fixed point, when the solve converged (not written)
  double wall_seconds = 0;       // this check's own time
  int attempts = 0;              // checks in the run, this one included
  /// The verdicts not confirmed before this one: their times and why.
  std::vector<double> rejected_at;
  std::vector<std::string> rejected_why;
};

struct RunResult {
  /// Stopped by SIGINT or SIGTERM (common/run/interrupt.hpp): no outcome, nothing to write;
  /// the checkpoint and live files stay for --resume.
  int interrupted_by = 0;
  Scene scene;
  ModelKind model = ModelKind::Axisym;  // the model that ran (never Auto)
  std::string model_reason;
  Outcome outcome = Outcome::TimeLimit;
  /// The steady criterion's value over the last window (shape residual in V, or area
  /// range): below steady_tolerance(scene) when the outcome is steady.
  double steady_residual = NAN;
  double time = 0;
  long steps = 0;
  long rhs_evaluations = 0;
  /// BDF: how the Newton iteration solved with I - gamma J ("dense LU", or "GMRES" where the
  /// dense matrices do not fit: 3D level 4).
  std::string linear_solver;
  double wall_seconds = 0;
  int threads = 1;
  double velocity = 0, pressure_drop = 0, area = 1, volume = 1;
  Profile profile;
  ProfileMetrics metrics;
  int capsule_nodes = 0, capsule_elements = 0, wall_nodes = 0;
  double wall_element_size = 0;  // 3D: wall elements over the central 4 ell, in ell (0: none)
  History history;
  std::vector<H5Dataset> shape;  // final shape and tensions, model-specific datasets
  std::string note;              // e.g. how tau2 was smoothed for compression zones
  /// Scene-specific metrics added to summary.json (e.g. taylor_deformation in shear).
  std::vector<std::pair<std::string, double>> extra_metrics;
  std::optional<FoldReport> folds;
  /// `--steady`: the solve, the stability check and the verification run.
  std::optional<SteadySolveReport> steady_solve;
  /// The check of the time-stepped steady verdict, where the model makes one.
  std::optional<SteadyCheck> steady_check;
  /// 3D: the z = 0 cross-section (x, y), written as cross_section.csv.
  std::vector<std::array<double, 2>> cross_section;
  /// The model's final state vector (model-specific; axisym: the start of a continuation).
  std::vector<double> state;
  /// Further text files of the run folder (e.g. result.xmf), name -> content.
  std::vector<std::pair<std::string, std::string>> extra_files;
};

/// summary.json (DESIGN section 9), profile.csv and result.h5 in dir (created if needed).
void write_run(const RunResult& r, const std::filesystem::path& dir);
/// The summary.json text of a run (also embedded by camax and compare).
std::string summary_json(const RunResult& r);

}  // namespace capsule::common
