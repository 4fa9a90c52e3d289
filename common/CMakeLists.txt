add_library(capsule_common
  constitutive.cpp pore_flow.cpp quadrature.cpp profile.cpp outcome.cpp scene.cpp io.cpp
  convergence.cpp run_output.cpp checkpoint.cpp driver.cpp run_folder.cpp steady_solve.cpp
  stability_davidson.cpp steady_branch.cpp dense_lu.cpp)
target_include_directories(capsule_common PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(capsule_common
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5
  SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
  SUNDIALS::sunlinsoldense SUNDIALS::sunlinsolspgmr SUNDIALS::sunlinsolspfgmr Spectra::Spectra)
target_compile_definitions(capsule_common PRIVATE CAPSULE_VERSION="${CAPSULE_GIT_VERSION}")
if(LAPACK_FOUND)
  target_compile_definitions(capsule_common PRIVATE CAPSULE_HAVE_LAPACK)
  target_link_libraries(capsule_common PRIVATE LAPACK::LAPACK)
endif()
