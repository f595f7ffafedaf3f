insd_add_library(insd_asl
  SOURCES src/csv_table.cpp src/asl_streams.cpp src/nmea_log.cpp src/dataset_info.cpp src/gnss_fixes.cpp
  LIBS insd_navmath insd_nmea tomlplusplus::tomlplusplus)
