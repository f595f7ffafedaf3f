insd_add_test(test_nmea
  SOURCES vectors_test.cpp gpsd_captures_test.cpp
  LIBS insd_nmea
  LABELS nmea TIMEOUT 120)
