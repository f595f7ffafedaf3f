# The ardupilot_dds sink: tf2_msgs/TFMessage on ArduPilot's "rt/ap/tf" (interfaces/dds/tf2_msgs.idl,
# which uses the ROS types the dds sink compiles). Not part of the TSan-only build.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

insd_add_dds_types(insd_ardupilot IDL ${CMAKE_SOURCE_DIR}/interfaces/dds/tf2_msgs.idl
  INCLUDES ${CMAKE_SOURCE_DIR}/interfaces/dds LIBS insd_dds_types)

insd_add_library(insd_ardupilot_sink
  SOURCES src/ardupilot_sink.cpp src/ardupilot_tf.cpp
  LIBS insd_ardupilot_types insd_dds_sink insd_navmath spdlog::spdlog Eigen3::Eigen)

insd_add_plugin(ardupilot_dds SOURCES src/plugin.cpp LIBS insd_ardupilot_sink)
