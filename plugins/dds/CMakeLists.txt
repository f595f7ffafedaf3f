# The dds sink: generated DDS types (from interfaces/dds/*.idl), the sink library the tests and
# insd-echo link, and the plugin module. Nothing here takes part in the TSan-only build (Cyclone
# itself is not instrumented, so TSan would only report noise from inside it).
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

# The generated DDS types, compiled once (insd_add_dds_types in cmake/InsdHelpers.cmake).
insd_add_dds_types(insd_dds
  IDL ${CMAKE_SOURCE_DIR}/interfaces/dds/ros2_msgs.idl ${CMAKE_SOURCE_DIR}/interfaces/dds/insd_msgs.idl)

insd_add_library(insd_dds_sink
  SOURCES src/dds_sink.cpp src/ros_frames.cpp src/ros_messages.cpp src/insd_messages.cpp src/topics.cpp
          src/utc_clock.cpp src/security.cpp src/domain_participant.cpp
  LIBS insd_dds_types insd_navmath spdlog::spdlog Eigen3::Eigen ${CMAKE_DL_LIBS})

insd_add_plugin(dds SOURCES src/plugin.cpp LIBS insd_dds_sink)
