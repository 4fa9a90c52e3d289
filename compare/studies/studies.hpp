#pragma once
// Studies of where the methods fail and how they converge (DESIGN sections 10-11), and the
// performance table. Each writes CSV and figures into `out` and returns true when it finished.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace capsule::compare {

/// Failure studies: "stability" (largest stable fixed step against Ca and mesh level,
/// eq. 2.17), "film" (thin-film limit in a/R), "folds" (wavelength of the 3D hoop-tension
/// oscillation against the mesh level). Throws InputError for another name.
bool study_command(const std::string& name, bool quick, const std::filesystem::path& out);

/// `study convergence` (study_convergence.cpp): the 3D model at levels 2, 3, 4 and a finer
/// wall against axisym level 4 (quick: 3D levels 1, 2 against axisym level 3 at
/// a/R = 0.8, Ca = 0.02).
bool convergence_study(bool quick, const std::filesystem::path& out);

/// Which runs the work-precision study may start: every missing one; with `quick` none of the
/// axisymmetric level 5 and 3D level 4 (the long ones); with `cached_only` none at all (the
/// records are redrawn from the runs in the cache).
struct WorkPrecisionRuns {
  bool quick = false;
  bool cached_only = false;
};

/// `study work-precision` (work_precision.cpp): error against cost for each model, mesh level
/// and membrane on two circular-pore cases; runs are `program run` processes kept in `cache`
/// (finished ones are reused).
bool work_precision_study(const std::string& program, const WorkPrecisionRuns& runs,
                          const std::filesystem::path& cache, const std::filesystem::path& out);

/// `study steady-check` (steady_check_study.cpp): the axisymmetric model's checked steady
/// verdict and the shape criterion's first one against runs to t = 30, at small Ca (a/R
/// 0.6-0.9) and levels 3-5 (quick: 3-4); runs are `program run` processes kept in `cache`.
bool steady_check_study(const std::string& program, const WorkPrecisionRuns& runs,
                        const std::filesystem::path& cache, const std::filesystem::path& out);

/// `capsule report` (report.cpp): the work-precision study (runs from `cache`), the main job and
/// the bench, written as validation.md, performance.md and the work-precision figure into out;
/// `sections` (made by layers above, e.g. the inference's coverage) end validation.md.
bool report_command(const std::string& program, const WorkPrecisionRuns& runs,
                    const std::filesystem::path& cache, const std::filesystem::path& steady_cache,
                    const std::filesystem::path& out,
                    const std::vector<std::function<std::string()>>& sections = {});
/// Prints the performance table of DESIGN section 11 (`part`: all, or one of its parts).
bool bench_command(bool quick, const std::string& part = "all");

}  // namespace capsule::compare
