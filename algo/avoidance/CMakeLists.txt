# The avoidance (seed 000, section 4) and the decision layer's inputs: the
# obstacle list reads the frontal detector's result and the tracks.
loom_algo_method(avoidance
  SOURCES avoidance.cpp avoidance_navigator.cpp mission_path.cpp obstacle_list.cpp
  LINKS loom_algo_common loom_algo_expansion loom_algo_tracking)
