loom_algo_method(motion
  SOURCES background_subtraction.cpp homography.cpp motion_detector.cpp perspective_warp.cpp
  LINKS loom_algo_common opencv_video)
