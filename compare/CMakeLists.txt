# compare/: the comparison layer on top of both models, one library per job (compare/README.md).
# Each sees only the libraries it links; tools/check_layers.cmake refuses an include that
# crosses these lines. cli/ is the only part that sees CLI11 and exit statuses.

# Cases as text and as folders: the scene's text form, case files (TOML), case runs as
# processes, the job pool, reading run results.
add_library(capsule_cases STATIC cases/scene_text.cpp cases/case_file.cpp cases/case_runs.cpp
  cases/jobs.cpp cases/results.cpp)
target_link_libraries(capsule_cases PUBLIC capsule_run nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)

# gnuplot figures from the templates of data/gnuplot.
add_library(capsule_figures STATIC figures/gnuplot.cpp figures/figures.cpp)
target_link_libraries(capsule_figures PUBLIC capsule_cases)
# The data folder is found at run time ($CAPSULE_DATA_DIR; else the source tree's data/ for a
# program of the build tree, so that an edited template needs no rebuild; else share/capsule-pore
# beside the installed binary).
set_source_files_properties(figures/gnuplot.cpp PROPERTIES COMPILE_DEFINITIONS
  "CAPSULE_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\";CAPSULE_SHARE_SUFFIX=\"${CMAKE_INSTALL_DATADIR}/capsule-pore\";CAPSULE_BUILD_DIR=\"${PROJECT_BINARY_DIR}\"")

# Both models on one scene: comparison, the two pores, charts, agreement, first guesses.
add_library(capsule_pairing STATIC pairing/compare.cpp pairing/pores.cpp pairing/chart.cpp
  pairing/agreement.cpp pairing/first_guess.cpp pairing/run_checks.cpp)
target_link_libraries(capsule_pairing PUBLIC capsule_figures capsule_axisym capsule_threed
  PRIVATE OpenMP::OpenMP_CXX)

add_library(capsule_camax STATIC camax/camax.cpp camax/camax_table.cpp)
target_link_libraries(capsule_camax PUBLIC capsule_pairing)

add_library(capsule_sweep STATIC sweep/sweep.cpp sweep/database.cpp)
target_link_libraries(capsule_sweep PUBLIC capsule_figures)

add_library(capsule_inverse STATIC inverse/infer.cpp inverse/databases.cpp inverse/coverage.cpp inverse/synthetic.cpp inverse/law_study.cpp
  inverse/posterior.cpp inverse/contour.cpp inverse/laws.cpp)
target_link_libraries(capsule_inverse PUBLIC capsule_sweep capsule_axisym capsule_figures)

add_library(capsule_studies STATIC studies/study.cpp studies/study_convergence.cpp
  studies/bench.cpp studies/work_precision.cpp studies/steady_check_study.cpp studies/report.cpp)
target_link_libraries(capsule_studies PUBLIC capsule_pairing PRIVATE OpenMP::OpenMP_CXX)

# The command line: parsing (CLI11), the subcommands, exit statuses.
add_library(capsule_cli STATIC cli/program.cpp cli/cli.cpp cli/cli_run.cpp cli/cli_camax.cpp
  cli/cli_compare.cpp cli/cli_study.cpp cli/cli_tools.cpp cli/cli_sweep.cpp cli/cli_infer.cpp
  cli/cli_report.cpp)
target_link_libraries(capsule_cli PUBLIC capsule_pairing capsule_camax capsule_sweep
  capsule_inverse capsule_studies CLI11::CLI11)
# Every subcommand's file parses CLI11, a large header-only library: once is enough.
target_precompile_headers(capsule_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <filesystem>
  <string> <vector>)

add_executable(capsule cli/main.cpp)
target_link_libraries(capsule PRIVATE capsule_cli)
install(TARGETS capsule RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
