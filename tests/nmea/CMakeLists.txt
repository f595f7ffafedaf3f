insd_add_test(test_nmea
  SOURCES vectors_test.cpp gpsd_captures_test.cpp framer_test.cpp nav_datasets_test.cpp assembler_test.cpp
  LIBS insd_nmea
  LABELS nmea TIMEOUT 120)
