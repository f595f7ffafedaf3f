insd_add_library(insd_ins
  SOURCES
    src/strapdown.cpp
    src/error_state.cpp
    src/error_state_filter.cpp
    src/observations.cpp
    src/gnss_updates.cpp
    src/baro_updates.cpp
    src/drag_fusion.cpp
    src/alignment.cpp
    src/in_motion_alignment.cpp
    src/rest_detector.cpp
    src/option_reader.cpp
    src/ins_options.cpp
    src/ins_filter.cpp
    src/ins_estimator.cpp
    src/seed_position.cpp
  LIBS insd_navmath Eigen3::Eigen tomlplusplus::tomlplusplus)
