insd_add_plugin(gps_nmea SOURCES gps_nmea_plugin.cpp serial_port.cpp LIBS insd_nmea spdlog::spdlog)
