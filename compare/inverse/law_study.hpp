#pragma once
// `capsule study laws` (issue 30 item 4, the paper's "discriminating power"): how often
// `infer --compare-laws` names the law that made a capsule, from its contour and from L and
// a_app, at the errors infer assumes.

#include <filesystem>
#include <string>
#include <vector>

namespace capsule::compare {

/// What the law study runs: for each database (one per membrane law, same pore), `runs`
/// random off-grid runs of its own scene, each measured `draws` times.
struct LawStudyRuns {
  std::vector<std::filesystem::path> databases;
  int runs = 12, draws = 10, jobs = 2;
  unsigned seed = 1;
  bool cached_only = false;
};
/// Writes laws.csv (one row per draw and input) and laws_summary.csv (named right, wrong,
/// undecided per input, true law and Ca band) in `out`; runs are `program run` processes kept
/// in cache/<law>/.
bool law_study(const std::string& program, const LawStudyRuns& runs,
               const std::filesystem::path& cache, const std::filesystem::path& out);
/// laws_summary.csv of `out` as a section of docs/validation.md; `command` made it.
std::string law_section(const std::filesystem::path& out, const std::string& command);

}  // namespace capsule::compare
