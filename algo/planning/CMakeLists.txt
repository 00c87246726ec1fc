# The closed-loop RRT planner and its execution loop (seed 001, section
# III.3, Algorithms 1-2), the decision over the planner's and the
# navigator's setpoints (algo/avoidance's NavigatorOutput), and the
# planner's obstacles built from the detections (planning_obstacles: the
# frontal obstacle, the tracks' states).
loom_algo_method(planning
  SOURCES vehicle_model.cpp predicted_obstacle.cpp collision_prediction.cpp collision_probability.cpp cl_rrt.cpp execution_loop.cpp decision.cpp
          static_obstacle_memory.cpp planning_obstacles.cpp
  LINKS loom_algo_common loom_algo_expansion loom_algo_tracking loom_algo_avoidance)
