#pragma once
// `capsule sweep` (DESIGN section 15): the scene `base` over the grid ratios x cas, each case
// a run folder in out/cases; run locally (`jobs` at once) or, with `slurm`, written as a Slurm
// job array of the cases not finished (and submitted unless `submit` is false); then the
// cases found are collected into out/database.csv, status.csv and README.md.

#include <filesystem>
#include <string>
#include <vector>

#include "common/physics/scene.hpp"

namespace capsule::compare {

struct SweepOptions {
  common::Scene base;
  std::vector<double> ratios, cas;
  int jobs = 2;
  bool slurm = false, submit = true, collect_only = false;
  std::string slurm_options;  // extra sbatch options, e.g. "--partition=short"
};
/// Metrics held though the shape criterion was never met: a plain membrane folded at the
/// mesh scale (hoop compression, section 5 of the paper) flutters there for ever, above the
/// shape tolerance, while L, L_a and v_O stand still. Such a case is charted like a steady
/// one, with its drift in the CSV. The bound, 3e-3, is a third of the 1 % at which a chart is
/// read; above it are fold-pattern jumps and creep near Ca_max.
constexpr double kDriftWindow = 10.0;  // time units at the end of the run
constexpr double kStationaryDrift = 3e-3;
/// The largest relative range of L, L_a and v_O over the last kDriftWindow of the run in
/// `dir` (its history.csv); NaN when the run is shorter or has no history.
double metric_drift(const std::filesystem::path& dir);
/// Whether a finished run with this outcome and drift is charted (`stationary`): steady, or
/// at its time limit with a drift below kStationaryDrift.
bool charted_outcome(const std::string& outcome, double drift);

/// True when every case ran (or was left to a process already running it); throws
/// InputError for a folder it may not write.
bool sweep_command(const std::string& program, const SweepOptions& o,
                   const std::filesystem::path& out);
/// `sweep --collect`: database.csv, status.csv and README.md from the folders in out.
bool sweep_collect(const std::filesystem::path& out);
/// One Slurm array task: the case in `dir` from its input.toml.
bool sweep_task(const std::string& program, const std::filesystem::path& dir);

}  // namespace capsule::compare
