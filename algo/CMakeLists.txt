# Pure algorithms: inputs in, results out. Depends on OpenCV (core,
# features2d, video) and Eigen only; never on hal/ or firmware/.
file(GLOB LOOM_ALGO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(loom_algo STATIC ${LOOM_ALGO_SOURCES})
target_include_directories(loom_algo PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(loom_algo SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(loom_algo PUBLIC opencv_core opencv_features2d opencv_video Eigen3::Eigen)
loom_project_warnings(loom_algo)
