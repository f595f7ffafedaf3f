# The replay core is a static library so tests drive it directly with a fake SourceContext.
insd_add_library(insd_replay_core
  SOURCES src/replay_options.cpp src/replay_data.cpp src/replay_source.cpp
  LIBS insd_asl insd_nmea insd_navmath Eigen3::Eigen spdlog::spdlog)
insd_add_plugin(replay SOURCES src/replay_plugin.cpp LIBS insd_replay_core)
