add_library(capsule_axisym ring_kernel.cpp spline.cpp meridian.cpp boundary.cpp model.cpp operators.cpp run.cpp
  steady.cpp)
# KINSOL for the steady branch (steady.cpp); time stepping is the common driver's.
target_link_libraries(capsule_axisym PUBLIC capsule_common
  PRIVATE SUNDIALS::kinsol SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
