# The base every layer builds on: capacities, fixed containers, span, byte
# arena, object pool, image view. Header-only, no OpenCV, no Eigen.
add_library(loom_core INTERFACE)
target_include_directories(loom_core INTERFACE ${CMAKE_SOURCE_DIR})
