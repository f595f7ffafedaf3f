insd_add_library(insd_asl
  SOURCES src/csv_table.cpp src/asl_streams.cpp src/nmea_log.cpp src/dataset_info.cpp
  LIBS insd_navmath tomlplusplus::tomlplusplus)
