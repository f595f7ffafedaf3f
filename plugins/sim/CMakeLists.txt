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
#   build/release/bin/insd-accuracy --build build/release --data build/release/uav-heldout
set(INSD_UAV_FLIGHTS uav_survey uav_figure8)
# The held-out flights (tests/ins/flights: other seeds, winds, gusts, drag, motor fields, barometer
# errors; never tuned on) go to uav-heldout/, so that make test can hold their figures too.
set(INSD_UAV_HELDOUT_FLIGHTS uav_heldout_motor uav_heldout_calm uav_heldout_gusty uav_heldout_baro)
set(uav_flight_dirs)
foreach(flight ${INSD_UAV_FLIGHTS} ${INSD_UAV_HELDOUT_FLIGHTS})
  if(flight IN_LIST INSD_UAV_HELDOUT_FLIGHTS)
    set(dir ${CMAKE_BINARY_DIR}/uav-heldout/nav/${flight})
    set(config ${CMAKE_SOURCE_DIR}/tests/ins/flights/${flight}.toml)
  else()
    set(dir ${CMAKE_BINARY_DIR}/uav-data/nav/${flight})
    set(config ${CMAKE_CURRENT_SOURCE_DIR}/flights/${flight}.toml)
  endif()
  add_custom_command(
    OUTPUT ${dir}/dataset.toml
    COMMAND ${CMAKE_COMMAND} -DINSD=$<TARGET_FILE:insd> -DPLUGINS=${INSD_PLUGIN_OUTPUT_DIR}
            -DCONFIG=${config} -DOUT=${dir} -DGNSS_LATENCY_S=0
            -P ${CMAKE_CURRENT_SOURCE_DIR}/flights/record_flight.cmake
    DEPENDS ${config}
            ${CMAKE_CURRENT_SOURCE_DIR}/flights/record_flight.cmake
            insd insd_plugin_sim insd_plugin_ekf insd_plugin_complementary insd_plugin_recorder
    COMMENT "Recording the simulated UAV flight ${flight}"
    VERBATIM)
  list(APPEND uav_flight_dirs ${dir}/dataset.toml)
endforeach()
# The survey again without its barometer (baro0/ left out of a copy): the vertical on GNSS and the
# INS alone, through the outage (issue 17: no worse than the raw GPS's without a barometer).
set(survey_dir ${CMAKE_BINARY_DIR}/uav-data/nav/uav_survey)
set(nobaro_dir ${CMAKE_BINARY_DIR}/uav-data/nav/uav_survey_nobaro)
add_custom_command(
  OUTPUT ${nobaro_dir}/dataset.toml
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${nobaro_dir}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${survey_dir} ${nobaro_dir}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${nobaro_dir}/baro0
  DEPENDS ${survey_dir}/dataset.toml
  COMMENT "Copying the simulated UAV survey without its barometer"
  VERBATIM)
list(APPEND uav_flight_dirs ${nobaro_dir}/dataset.toml)
add_custom_target(uav_flights DEPENDS ${uav_flight_dirs})

# The seed-grade robot scenarios (seed/seed_scenarios.cmake): cmake --build build/release --target seed_scenarios
include(seed/seed_scenarios.cmake)
