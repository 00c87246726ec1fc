loom_algo_method(tracking
  SOURCES bearing_ekf.cpp box_kalman.cpp box_measurement.cpp range_bank.cpp multi_target_tracker.cpp obstacle_state_estimator.cpp track_reporting.cpp
  LINKS loom_algo_common)
