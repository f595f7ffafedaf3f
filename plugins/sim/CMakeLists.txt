# The simulated robot: a static core (tests link it directly) and the loadable "sim" plugin.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
insd_add_library(insd_sim
  SOURCES src/course.cpp src/truth_model.cpp src/sensor_errors.cpp src/gps_model.cpp
          src/utc.cpp src/option_reader.cpp src/nmea_writer.cpp src/sim_source.cpp
  LIBS insd_navmath insd_nmea Eigen3::Eigen)
set_target_properties(insd_sim PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
insd_add_plugin(sim SOURCES src/sim_plugin.cpp LIBS insd_sim)
