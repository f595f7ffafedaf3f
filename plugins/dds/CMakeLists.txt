# The dds sink: generated DDS types (from interfaces/dds/*.idl), the sink library the tests and
# insd-echo link, and the plugin module. Nothing here takes part in the TSan-only build (Cyclone
# itself is not instrumented, so TSan would only report noise from inside it).
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

# idlc_generate() gives an INTERFACE target whose sources would be compiled again in every user;
# compile them once into a static library instead. Default extensibility final, as ROS 2 needs.
idlc_generate(TARGET insd_dds_idl
  FILES ${CMAKE_SOURCE_DIR}/interfaces/dds/ros2_msgs.idl ${CMAKE_SOURCE_DIR}/interfaces/dds/insd_msgs.idl
  DEFAULT_EXTENSIBILITY final)
get_target_property(insd_dds_generated insd_dds_idl INTERFACE_SOURCES)
add_library(insd_dds_types STATIC ${insd_dds_generated})
add_dependencies(insd_dds_types insd_dds_idl_generate)
target_include_directories(insd_dds_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(insd_dds_types PUBLIC CycloneDDS::ddsc)

insd_add_library(insd_dds_sink
  SOURCES src/dds_sink.cpp src/ros_frames.cpp src/ros_messages.cpp src/insd_messages.cpp src/topics.cpp
          src/utc_clock.cpp src/security.cpp src/domain_participant.cpp
  LIBS insd_dds_types insd_navmath spdlog::spdlog Eigen3::Eigen ${CMAKE_DL_LIBS})

insd_add_plugin(dds SOURCES src/plugin.cpp LIBS insd_dds_sink)
