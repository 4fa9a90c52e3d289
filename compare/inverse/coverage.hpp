#pragma once
// `capsule study coverage` (issue 30 item 2): how often the intervals of `capsule infer`
// (infer.hpp) on a square-pore database hold the truth of runs off its grid.

#include <filesystem>
#include <string>

namespace capsule::compare {

/// What the coverage study runs: `runs` random off-grid cases of `database`'s scene (none with
/// cached_only), `jobs` at once, each measured `draws` times.
struct CoverageRuns {
  std::filesystem::path database;
  int runs = 30, draws = 20, jobs = 2;
  unsigned seed = 1;
  bool cached_only = false;
};
/// `study coverage` (coverage.cpp): how often the intervals of `capsule infer` on a
/// square-pore database hold the truth of runs off its grid; runs are `program run` processes
/// kept in `cache`.
bool coverage_study(const std::string& program, const CoverageRuns& runs,
                    const std::filesystem::path& cache, const std::filesystem::path& out);
/// The study's tables in `out` (coverage_summary.csv, coverage.csv) as a section of
/// docs/validation.md; `command` is the one that made them.
std::string coverage_section(const std::filesystem::path& out, const std::string& command);
}  // namespace capsule::compare
