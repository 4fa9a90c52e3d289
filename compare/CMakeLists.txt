# The comparison layer as a library (the tests use its agreement metrics) and the program.
add_library(capsule_compare STATIC bench.cpp camax.cpp camax_table.cpp chart.cpp
  compare.cpp figures.cpp gnuplot.cpp jobs.cpp study.cpp case_file.cpp cli.cpp cli_run.cpp
  cli_camax.cpp cli_compare.cpp cli_study.cpp cli_tools.cpp run_checks.cpp first_guess.cpp
  study_convergence.cpp case_runs.cpp sweep.cpp cli_sweep.cpp infer.cpp cli_infer.cpp pores.cpp database.cpp databases.cpp)
target_include_directories(capsule_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capsule_compare PUBLIC capsule_axisym capsule_threed capsule_common
  nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus)
# The gnuplot templates are read at run time from the source tree (data/gnuplot), so that
# an edited template takes effect without a rebuild; $CAPSULE_DATA_DIR overrides it.
set_source_files_properties(gnuplot.cpp PROPERTIES
  COMPILE_DEFINITIONS "CAPSULE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\"")
# sweep.json and the database README name the program version, as summary.json does.
set_source_files_properties(sweep.cpp PROPERTIES
  COMPILE_DEFINITIONS "CAPSULE_VERSION=\"${CAPSULE_GIT_VERSION}\"")
add_executable(capsule main.cpp)
target_link_libraries(capsule PRIVATE capsule_compare)
