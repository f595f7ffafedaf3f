# The "mavlink" sink: NavState -> MAVLink 2 ODOMETRY + HEARTBEAT (+ GPS_INPUT) over UDP or a serial port (the
# ArduPilot route). A static core (tests link it directly) and the loadable plugin.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
# The serial port is the GNSS plugin's (raw 8N1, non-blocking), compiled in rather than copied;
# the clock is the runtime's header-only one.
insd_add_library(insd_mavlink_sink
                 SOURCES src/odometry.cpp src/gps_input.cpp src/link.cpp src/mavlink_sink.cpp ${CMAKE_SOURCE_DIR}/plugins/gps_nmea/serial_port.cpp
                 LIBS insd_mavlink insd_navmath Eigen3::Eigen spdlog::spdlog)
# rate_gate.hpp (header-only, the DDS outputs' rate gate) paces GPS_INPUT; nothing of Cyclone.
target_include_directories(insd_mavlink_sink PUBLIC ${CMAKE_SOURCE_DIR}/plugins/gps_nmea
                           ${CMAKE_SOURCE_DIR}/plugins/dds/include
                           PRIVATE ${CMAKE_SOURCE_DIR}/runtime/core/include)
set_target_properties(insd_mavlink_sink PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
insd_add_plugin(mavlink SOURCES src/mavlink_plugin.cpp LIBS insd_mavlink_sink)
