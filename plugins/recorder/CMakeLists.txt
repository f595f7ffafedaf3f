# The recorder core is a static library so tests drive it directly (configure, consume, stop).
insd_add_library(insd_recorder_core
  SOURCES src/number_format.cpp src/nmea_writer.cpp src/csv_writer.cpp src/recorder_sink.cpp
  LIBS insd_asl insd_nmea insd_navmath spdlog::spdlog)
insd_add_plugin(recorder SOURCES src/recorder_plugin.cpp LIBS insd_recorder_core)
