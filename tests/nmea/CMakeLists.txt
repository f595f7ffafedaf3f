insd_add_test(test_nmea
  SOURCES vectors_test.cpp gpsd_captures_test.cpp framer_test.cpp nav_datasets_test.cpp assembler_test.cpp mtk_test.cpp
  LIBS insd_nmea
  LABELS nmea TIMEOUT 120)

# insd-nmea run as a program.
insd_add_test(test_insd_nmea_tool SOURCES tool_test.cpp LABELS nmea TIMEOUT 60)
if(TARGET insd-nmea AND TARGET test_insd_nmea_tool)
  add_dependencies(test_insd_nmea_tool insd-nmea)
endif()

# The serial path for real: the gps_nmea plugin (loaded from its .so) reading a pseudo-terminal.
insd_add_test(test_gps_nmea_pty
  SOURCES gps_nmea_pty_test.cpp
  LIBS insd_nmea spdlog::spdlog util dl
  LABELS nmea TIMEOUT 120)
if(TARGET insd_plugin_gps_nmea AND TARGET test_gps_nmea_pty)
  add_dependencies(test_gps_nmea_pty insd_plugin_gps_nmea)
endif()

# The framer + parser fuzz target lives in tests/fuzz with the other parsers' targets.

insd_add_bench(bench_nmea SOURCES bench_nmea.cpp LIBS insd_nmea)
