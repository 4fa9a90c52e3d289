add_library(capsule_threed mesh.cpp membrane.cpp single_layer.cpp model.cpp cuts.cpp run.cpp wall.cpp wall_solver.cpp)
target_link_libraries(capsule_threed PUBLIC capsule_common OpenMP::OpenMP_CXX)
