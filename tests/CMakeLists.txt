include(GoogleTest)
# One executable per test file, grouped like the code (tests/common, axisym, threed, compare),
# each linking the smallest library it needs. The label follows the file's prefix: test_* unit,
# verify_* verification, study_* study (CI runs the first two, `ctest -LE study`).
# Tests that run the program get its path (CAPSULE_BINARY) and the fault-injecting harness
# (CAPSULE_FAULTY_BINARY, tests/support/faulty_capsule.cpp); data/ is read in place.

# The program with a fault injected through the run's fault seam; a test harness only.
add_executable(faulty_capsule support/faulty_capsule.cpp)
target_link_libraries(faulty_capsule PRIVATE capsule_cli)

# The test oracle of the axisymmetric steady branch (KINSOL), beside the product's continuation.
add_library(capsule_kinsol_oracle STATIC oracles/kinsol_branch.cpp)
target_link_libraries(capsule_kinsol_oracle PUBLIC capsule_axisym
  PRIVATE SUNDIALS::kinsol SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

# ctest -j2 runs two tests at once, many of them on two OpenMP threads: threads that spin while
# they wait would take the cores from the other test (a pair of 3D tests ran 2.4 times slower).
set(test_environment OMP_WAIT_POLICY=PASSIVE)

# GoogleTest's header and the standard headers most tests use, parsed once for all of them.
# Every test compiles with OpenMP (the 3D ones need it), so that one PCH fits all their flags.
add_executable(capsule_test_pch support/pch_main.cpp)
target_compile_options(capsule_test_pch PRIVATE -O1)
target_link_libraries(capsule_test_pch PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
  OpenMP::OpenMP_CXX)
target_precompile_headers(capsule_test_pch PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <cmath>
  <filesystem> <fstream> <string> <vector> <sstream> <algorithm>)

# capsule_test(<folder>/<file> <libraries>...): the label from the file name's prefix.
function(capsule_test file)
  get_filename_component(name ${file} NAME_WE)
  string(REGEX MATCH "^[a-z]+" prefix ${name})
  if(prefix STREQUAL "test")
    set(label unit)
  elseif(prefix STREQUAL "verify")
    set(label verification)
  elseif(prefix STREQUAL "study")
    set(label study)
  else()
    message(FATAL_ERROR "tests/${file}: the name must start with test_, verify_ or study_")
  endif()
  add_executable(${name} ${file})
  # The code under test is in the optimised libraries; the tests themselves compile at -O1,
  # a third faster to build.
  target_compile_options(${name} PRIVATE -O1)
  target_precompile_headers(${name} REUSE_FROM capsule_test_pch)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main nlohmann_json::nlohmann_json
    OpenMP::OpenMP_CXX)
  add_dependencies(${name} capsule faulty_capsule)
  target_compile_definitions(${name} PRIVATE CAPSULE_BINARY="$<TARGET_FILE:capsule>"
    CAPSULE_FAULTY_BINARY="$<TARGET_FILE:faulty_capsule>"
    CAPSULE_DATA_DIR="${PROJECT_SOURCE_DIR}/data" CAPSULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT ${test_environment}
    DISCOVERY_TIMEOUT 60)
  set_property(GLOBAL APPEND PROPERTY capsule_test_files ${file})
endfunction()

# common/: physics, solvers, run.
foreach(t constitutive convergence outcome pore_flow profile quadrature scene)
  capsule_test(common/test_${t}.cpp capsule_physics)
endforeach()
foreach(t dense_lu stability_davidson)
  capsule_test(common/test_${t}.cpp capsule_solvers)
endforeach()
capsule_test(common/test_krylov_bdf.cpp capsule_run)
capsule_test(common/test_steady_fallback.cpp capsule_run)
capsule_test(common/test_steady_check.cpp capsule_run)
capsule_test(common/test_io.cpp capsule_run HDF5::HDF5)
capsule_test(common/test_layers.cpp)
capsule_test(common/test_reference_data.cpp)
capsule_test(common/verify_run_folder.cpp capsule_run HDF5::HDF5)
capsule_test(common/verify_run_driver.cpp)
capsule_test(common/verify_stall.cpp)

# axisym/
foreach(t test_axisym_operators test_meridian test_ring_kernel verify_axisym study_refinement)
  capsule_test(axisym/${t}.cpp capsule_axisym)
endforeach()
capsule_test(axisym/verify_steady.cpp capsule_kinsol_oracle)

# threed/
foreach(t test_threed_fe test_threed_jacobian_float test_threed_near_grid
    test_threed_single_layer test_threed_stokeslet test_threed_wall test_threed_wall_solver
    verify_threed_krylov verify_threed_restart)
  capsule_test(threed/${t}.cpp capsule_threed)
endforeach()

# compare/: the comparison layer and the program.
foreach(t test_case_file test_cli test_cli_contract test_plot_contract verify_camax verify_sweep
    verify_reliability verify_steady_check verify_coverage verify_laws
    study_camax study_convergence study_failures)
  capsule_test(compare/${t}.cpp)
endforeach()
foreach(t verify_tension_field verify_threed_pore verify_threed_unbounded)
  capsule_test(compare/${t}.cpp capsule_axisym capsule_threed)
endforeach()
capsule_test(compare/test_plumbing.cpp capsule_figures)
capsule_test(compare/study_threed_level4.cpp capsule_figures)
capsule_test(compare/test_camax_search.cpp capsule_camax)
capsule_test(compare/test_first_guess.cpp capsule_pairing)
capsule_test(compare/verify_compare.cpp capsule_pairing)
capsule_test(compare/verify_steady_solve.cpp capsule_pairing capsule_kinsol_oracle)
foreach(t test_infer test_contour verify_infer verify_square_database verify_feedback)
  capsule_test(compare/${t}.cpp capsule_inverse)
endforeach()
capsule_test(compare/study_square_roundtrip.cpp capsule_inverse capsule_threed)

# The sweep on a real single-node Slurm started by the test (compare/sweep_slurm.sh); labels
# verification and slurm. slurm-wlm is a declared dependency (scripts/deps.sh): the test fails,
# not skips, where it is missing.
add_test(NAME SweepSlurm.SameDatabaseAsLocalJobsAndRerunsOnlyMissing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare/sweep_slurm.sh $<TARGET_FILE:capsule>)
set_tests_properties(SweepSlurm.SameDatabaseAsLocalJobsAndRerunsOnlyMissing PROPERTIES
  LABELS "verification;slurm" TIMEOUT 900 ENVIRONMENT ${test_environment})

# Malformed input thrown at every command (compare/fuzz_cli.sh, issue 29): each refused with
# exit 2 and one line, nothing outside its scratch folder changed.
add_test(NAME Fuzz.MalformedInputIsRefusedAndChangesNothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare/fuzz_cli.sh $<TARGET_FILE:capsule>
    ${PROJECT_SOURCE_DIR})
set_tests_properties(Fuzz.MalformedInputIsRefusedAndChangesNothing PROPERTIES
  LABELS verification TIMEOUT 120 ENVIRONMENT ${test_environment})

# Every test file is registered above: one left out would never run.
file(GLOB_RECURSE present RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test_*.cpp verify_*.cpp study_*.cpp)
get_property(registered GLOBAL PROPERTY capsule_test_files)
foreach(f ${present})
  if(NOT f IN_LIST registered)
    message(FATAL_ERROR "tests/${f} is not registered in tests/CMakeLists.txt")
  endif()
endforeach()

# The README's tour (tests/docs/readme_tour.sh), label docs: its fast blocks in one test, in
# order and in one scratch folder; each block marked slow in a test of its own, labels docs
# and study. Re-read whenever README.md changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/README.md)
file(STRINGS ${PROJECT_SOURCE_DIR}/README.md readme_fences REGEX "^```sh slow")
list(LENGTH readme_fences slow_blocks)
set(tour ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_tour.sh)
add_test(NAME Docs.ReadmeTour COMMAND bash ${tour} ${PROJECT_SOURCE_DIR}/README.md
  $<TARGET_FILE_DIR:capsule> fast)
set_tests_properties(Docs.ReadmeTour PROPERTIES LABELS docs TIMEOUT 1200
  ENVIRONMENT ${test_environment})
if(slow_blocks GREATER 0)
  foreach(k RANGE 1 ${slow_blocks})
    add_test(NAME Docs.ReadmeTourSlow${k} COMMAND bash ${tour} ${PROJECT_SOURCE_DIR}/README.md
      $<TARGET_FILE_DIR:capsule> slow ${k})
    set_tests_properties(Docs.ReadmeTourSlow${k} PROPERTIES LABELS "docs;study" TIMEOUT 7200
      ENVIRONMENT ${test_environment})
  endforeach()
endif()

# cmake --install: the installed program finds its templates and databases beside itself.
add_test(NAME Install.TheInstalledProgramReadsItsShareFolder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare/install_check.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Install.TheInstalledProgramReadsItsShareFolder PROPERTIES
  LABELS verification TIMEOUT 300)
