include(GoogleTest)
# One executable per label (unit | verification | study), discovered by ctest test by test
# with the label, so that CI can run the first two and skip studies. Three executables
# instead of one per file, each with a precompiled header of the heavy includes: the clean
# build is about a third faster (measured numbers in the README).
function(capsule_tests name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE capsule_compare GTest::gtest_main
    nlohmann_json::nlohmann_json HDF5::HDF5)  # HDF5: tests read and damage result files
  target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <nlohmann/json.hpp>
    <Eigen/Dense> <filesystem> <string> <vector>)
  add_dependencies(${name} capsule)  # CLI tests run the program
  # data/ is read in place (not copied) so that an edited reference table needs no rebuild.
  target_compile_definitions(${name} PRIVATE CAPSULE_BINARY="$<TARGET_FILE:capsule>"
    CAPSULE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 120)
endfunction()

# File prefix -> label: test_* unit, verify_* verification, study_* study.
foreach(pair test:unit verify:verification study:study)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 prefix)
  list(GET pair 1 label)
  file(GLOB files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${prefix}_*.cpp)
  capsule_tests(${label}_tests ${label} ${files})
endforeach()
