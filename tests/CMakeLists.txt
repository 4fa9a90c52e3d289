include(GoogleTest)
# capsule_test(name LABEL file...): one executable per unit, discovered by ctest with a label
# (unit | verification | study) so that CI can run the first two and skip studies.
function(capsule_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE capsule_compare GTest::gtest_main
    nlohmann_json::nlohmann_json)
  add_dependencies(${name} capsule)  # CLI tests run the program
  # data/ is read in place (not copied) so that an edited reference table needs no rebuild.
  target_compile_definitions(${name} PRIVATE CAPSULE_BINARY="$<TARGET_FILE:capsule>"
    CAPSULE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# File prefix -> label: test_* unit, verify_* verification, study_* study.
foreach(pair test:unit verify:verification study:study)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 prefix)
  list(GET pair 1 label)
  file(GLOB files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${prefix}_*.cpp)
  foreach(f ${files})
    get_filename_component(n ${f} NAME_WE)
    capsule_test(${n} ${label} ${f})
  endforeach()
endforeach()

# test_io and verify_run_folder read or damage HDF5 files with the HDF5 C++ API, which capsule_common links privately.
foreach(t test_io verify_run_folder)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE HDF5::HDF5)
  endif()
endforeach()

# The sweep on a real single-node Slurm started by the test (tests/sweep_slurm.sh); label
# slurm as well, so that a machine without slurm-wlm can leave it out (-LE slurm).
add_test(NAME SweepSlurm.SameDatabaseAsLocalJobsAndRerunsOnlyMissing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm.sh $<TARGET_FILE:capsule>)
set_tests_properties(SweepSlurm.SameDatabaseAsLocalJobsAndRerunsOnlyMissing PROPERTIES
  LABELS "verification;slurm" TIMEOUT 900)
