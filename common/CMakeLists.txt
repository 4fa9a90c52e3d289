# common/: what both models share, as three libraries, each seeing only the ones below it
# (common/README.md): physics <- solvers <- run. solvers needs no physics: it works on the
# Dynamics interface alone.
add_library(capsule_physics
  physics/constitutive.cpp physics/pore_flow.cpp physics/quadrature.cpp physics/profile.cpp
  physics/outcome.cpp physics/scene.cpp physics/convergence.cpp)
target_include_directories(capsule_physics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capsule_physics PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json)

add_library(capsule_solvers
  solvers/time_integrator.cpp solvers/dense_lu.cpp solvers/steady_solve.cpp
  solvers/steady_branch.cpp solvers/stability_davidson.cpp)
target_include_directories(capsule_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capsule_solvers
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
  SUNDIALS::sunlinsoldense SUNDIALS::sunlinsolspgmr SUNDIALS::sunlinsolspfgmr Spectra::Spectra)
if(LAPACK_FOUND)
  target_compile_definitions(capsule_solvers PRIVATE CAPSULE_HAVE_LAPACK)
  target_link_libraries(capsule_solvers PRIVATE LAPACK::LAPACK)
endif()

add_library(capsule_run
  run/driver.cpp run/live_files.cpp run/checkpoint.cpp run/io.cpp run/run_output.cpp
  run/run_folder.cpp run/steady_drive.cpp run/fault_seam.cpp run/version.cpp run/interrupt.cpp)
target_include_directories(capsule_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capsule_run PUBLIC capsule_physics capsule_solvers nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5)
# Only version.cpp sees the commit, so that a new commit recompiles one file; the commit is read
# at every build (scripts/git_version.cmake), not only when CMake configures.
set(commit_header ${PROJECT_BINARY_DIR}/generated/capsule_commit.hpp)
add_custom_target(capsule_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${commit_header}
          -DFALLBACK=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/scripts/git_version.cmake
  BYPRODUCTS ${commit_header}
  COMMENT "Reading the commit")
add_dependencies(capsule_run capsule_commit)
target_include_directories(capsule_run PRIVATE ${PROJECT_BINARY_DIR}/generated)
set_source_files_properties(run/version.cpp PROPERTIES
  COMPILE_DEFINITIONS "CAPSULE_VERSION=\"${PROJECT_VERSION}\""
  OBJECT_DEPENDS ${commit_header})
