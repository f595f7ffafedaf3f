# The px4_dds sink: PX4's message types (interfaces/dds/px4_msgs.idl, compiled by idlc), the sink
# library the tests link, and the plugin module. Not part of the TSan-only build (as plugins/dds).
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

insd_add_dds_types(insd_px4 IDL ${CMAKE_SOURCE_DIR}/interfaces/dds/px4_msgs.idl)

insd_add_library(insd_px4_sink
  SOURCES src/px4_sink.cpp src/px4_messages.cpp src/px4_topics.cpp
  LIBS insd_px4_types insd_dds_sink insd_navmath spdlog::spdlog Eigen3::Eigen)

insd_add_plugin(px4_dds SOURCES src/plugin.cpp LIBS insd_px4_sink)
