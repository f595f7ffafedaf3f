insd_add_tool(insd-nmea SOURCES main.cpp tpv_json.cpp LIBS insd_nmea)
