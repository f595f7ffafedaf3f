# The ardupilot_dds sink: tf2_msgs/TFMessage on ArduPilot's "rt/ap/tf" (interfaces/dds/tf2_msgs.idl,
# which uses the ROS types the dds sink compiles). Not part of the TSan-only build.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

idlc_generate(TARGET insd_ardupilot_idl
  FILES ${CMAKE_SOURCE_DIR}/interfaces/dds/tf2_msgs.idl
  INCLUDES ${CMAKE_SOURCE_DIR}/interfaces/dds
  DEFAULT_EXTENSIBILITY final)
get_target_property(insd_ardupilot_generated insd_ardupilot_idl INTERFACE_SOURCES)
add_library(insd_ardupilot_types STATIC ${insd_ardupilot_generated})
add_dependencies(insd_ardupilot_types insd_ardupilot_idl_generate)
target_include_directories(insd_ardupilot_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(insd_ardupilot_types PUBLIC insd_dds_types CycloneDDS::ddsc)

insd_add_library(insd_ardupilot_sink
  SOURCES src/ardupilot_sink.cpp src/ardupilot_tf.cpp
  LIBS insd_ardupilot_types insd_dds_sink insd_navmath spdlog::spdlog Eigen3::Eigen)

insd_add_plugin(ardupilot_dds SOURCES src/plugin.cpp LIBS insd_ardupilot_sink)
