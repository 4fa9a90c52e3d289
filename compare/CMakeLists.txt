# The comparison layer as a library (the tests use its agreement metrics) and the program.
add_library(capsule_compare STATIC bench.cpp camax.cpp camax_table.cpp chart.cpp
  compare.cpp figures.cpp study.cpp)
target_include_directories(capsule_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capsule_compare PUBLIC capsule_axisym capsule_threed capsule_common
  nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)
add_executable(capsule main.cpp)
target_link_libraries(capsule PRIVATE capsule_compare CLI11::CLI11 nlohmann_json::nlohmann_json)
