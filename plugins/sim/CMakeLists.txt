# The simulated robot: a static core (tests link it directly) and the loadable "sim" plugin.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
insd_add_library(insd_sim
  SOURCES src/course.cpp src/truth_model.cpp src/sensor_errors.cpp src/gps_model.cpp
          src/utc.cpp src/option_reader.cpp src/nmea_writer.cpp src/sim_source.cpp
          src/gnss_emitter.cpp src/flight_plan.cpp src/wind_model.cpp src/multirotor_truth.cpp
          src/rotor_effects.cpp src/baro_model.cpp src/multirotor_source.cpp
          src/robot_effects.cpp
  LIBS insd_navmath insd_nmea Eigen3::Eigen)
set_target_properties(insd_sim PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
insd_add_plugin(sim SOURCES src/sim_plugin.cpp LIBS insd_sim)

# Simulated UAV flights as ASL data sets in the build tree (never committed: ~30 MB each):
#   cmake --build build/release --target uav_flights
#   build/release/bin/insd-accuracy --build build/release --data build/release/uav-data
set(INSD_UAV_FLIGHTS uav_survey uav_figure8)
set(uav_flight_dirs)
foreach(flight ${INSD_UAV_FLIGHTS})
  set(dir ${CMAKE_BINARY_DIR}/uav-data/nav/${flight})
  add_custom_command(
    OUTPUT ${dir}/dataset.toml
    COMMAND ${CMAKE_COMMAND} -DINSD=$<TARGET_FILE:insd> -DPLUGINS=${INSD_PLUGIN_OUTPUT_DIR}
            -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/flights/${flight}.toml -DOUT=${dir}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/flights/record_flight.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flights/${flight}.toml
            ${CMAKE_CURRENT_SOURCE_DIR}/flights/record_flight.cmake
            insd insd_plugin_sim insd_plugin_ekf insd_plugin_complementary insd_plugin_recorder
    COMMENT "Recording the simulated UAV flight ${flight}"
    VERBATIM)
  list(APPEND uav_flight_dirs ${dir}/dataset.toml)
endforeach()
add_custom_target(uav_flights DEPENDS ${uav_flight_dirs})

# The seed-grade robot scenarios (seed/seed_scenarios.cmake): cmake --build build/release --target seed_scenarios
include(seed/seed_scenarios.cmake)
