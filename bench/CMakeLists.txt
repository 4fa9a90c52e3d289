# Standalone feasibility programs, not part of `capsule` (which links no GPL code).
# velocity_smoothness: jumps of the 3D pore velocity under small shape changes (what the
# steady solve's difference quotients see).
add_executable(velocity_smoothness velocity_smoothness.cpp)
target_link_libraries(velocity_smoothness PRIVATE capsule_threed)
# shape_smoothness: kinks and jumps of the load and the velocity at the scale of Newton steps.
add_executable(shape_smoothness shape_smoothness.cpp)
target_link_libraries(shape_smoothness PRIVATE capsule_threed)
# hmatrix_feasibility: the 3D single layer as a hierarchical matrix (hmat-oss, GPL-2+), built
# only where Debian's libhmat-oss-dev is installed.
find_package(HMAT QUIET)
if(HMAT_FOUND)
  add_executable(hmatrix_feasibility hmatrix_feasibility.cpp)
  target_link_libraries(hmatrix_feasibility PRIVATE capsule_threed HMAT::hmat)
endif()
