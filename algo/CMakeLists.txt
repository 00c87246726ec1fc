# Pure algorithms, one library per method: inputs in, results out. Depends
# on core/, OpenCV (core, features2d, video) and Eigen only; never on hal/,
# firmware/ or host_sim/ (tests/layering_check.sh enforces it).
#
# loom_algo_method(NAME SOURCES... LINKS libs...): one method's library.
function(loom_algo_method name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS" ${ARGN})
  add_library(loom_algo_${name} STATIC ${ARG_SOURCES})
  target_include_directories(loom_algo_${name} SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(loom_algo_${name} PUBLIC loom_core ${ARG_LINKS})
  loom_project_warnings(loom_algo_${name})
endfunction()

add_subdirectory(common)     # geometry, camera ROI, image helpers, the RNG
add_subdirectory(expansion)  # seed 000, Algorithm 1, Eq. 1-9
add_subdirectory(motion)     # seed 001, section III.1
add_subdirectory(tracking)   # seed 001, section III.2
add_subdirectory(avoidance)  # seed 000, section 4, Algorithms 3-4, Eq. 10-16
add_subdirectory(planning)   # seed 001, section III.3, Algorithms 1-2 (CL-RRT)

# Everything above, for the layers that use the whole module.
add_library(loom_algo INTERFACE)
target_link_libraries(loom_algo INTERFACE loom_algo_common loom_algo_expansion loom_algo_motion loom_algo_tracking
                                          loom_algo_avoidance loom_algo_planning)
