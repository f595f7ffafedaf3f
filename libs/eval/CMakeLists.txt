insd_add_library(insd_eval
  SOURCES src/attitude_error.cpp src/displacement.cpp src/estimate_track.cpp src/evaluate.cpp src/gnss_scores.cpp src/recording.cpp
  LIBS insd_asl insd_navmath Eigen3::Eigen)
