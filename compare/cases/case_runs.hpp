#pragma once
// Cases run as separate `capsule run` processes, each into a folder of its own (the chart's
// Ca cases, the sweep's grid). A case is written as input.toml, run into partial/, and its
// files renamed into the folder once summary.json exists, so a case folder is either
// finished (summary.json), failed or interrupted (run.log, partial/) or not run; a rerun
// runs only the cases without summary.json. The same function runs a case locally and in
// a Slurm array task, so the two give the same folder.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "common/physics/scene.hpp"

namespace capsule::compare {

struct CaseRun {
  common::Scene scene;  // every parameter that changes the result (threads as it runs)
  std::filesystem::path dir;
  std::string label;  // for progress lines, e.g. "Ca = 0.05, 3d"
  /// CPU seconds (all threads) after which the run's process is stopped (0: none), whatever
  /// else shares the machine; the case then counts as failed and keeps run.log and partial/.
  double cpu_limit_seconds = 0;
  /// A finished run folder whose steady shape the 3D steady solve starts from (`capsule run
  /// --first-guess`); empty: the model's own first guess. Not part of the case: the steady
  /// shape does not depend on where the solve starts.
  std::filesystem::path first_guess = {};
};

/// Writes dir/input.toml and runs `program run --case input.toml --quiet --out partial`
/// (with --first-guess when c has one)
/// (output in dir/run.log); true when the run finished (exit 0 and summary.json) or when
/// another process holds the case's lock (dir/.lock: it runs it; nothing is touched). Prints
/// one progress line unless quiet.
bool run_case(const std::string& program, const CaseRun& c, bool quiet);

/// Runs the case whose folder is dir from its input.toml (a Slurm array task): true when it
/// finished or another process holds it; throws InputError when dir holds no valid input.toml.
bool run_case_folder(const std::string& program, const std::filesystem::path& dir);

/// Why a finished case folder cannot stand for c: its case.toml (written by `capsule run`)
/// differs in a parameter that changes the result, or is missing; "" if it can.
std::string foreign_case(const CaseRun& c);

/// s in single quotes for the shell (a quote inside closes, escapes and reopens).
std::string shell_quoted(const std::string& s);

/// dir/summary.json, or null when there is none (the case did not finish).
nlohmann::json read_summary(const std::filesystem::path& dir);
/// Whether dir holds a finished run: a summary.json that parses, with an outcome (one cut
/// short by a full disk or a kill is not, and its case runs again).
bool has_summary(const std::filesystem::path& dir);
/// Whether another process holds dir's case lock (it is running that case now).
bool case_running(const std::filesystem::path& dir);

}  // namespace capsule::compare
