# Records one seed-grade robot scenario (cmake -P, called by the seed_scenarios target):
#   -DINSD=<bin/insd> -DPLUGINS=<lib/insd/plugins> -DSCENARIO_FILE=<seed/NAME.toml>
#   -DTEMPLATE=<seed/seed_robot.toml.in> -DSEED=<n> -DOUT=<folder>
# Composes the template and the scenario into <OUT>/../NAME.toml, then records it as
# record_flight.cmake records a flight, with vehicle = "ground" and imu_model = "itg3200-adxl345".
# gnss_latency_s = 0 as the UAV flights declare it: the sim stamps each fix at its epoch
# (sim_source.cpp), so a replay must not assume the default receiver delay the live run did not
# have; the receiver's wander (gnss_error_tau_s, gnss_error_sigma_m) the recorder writes itself.
foreach(v INSD PLUGINS SCENARIO_FILE TEMPLATE SEED OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "record_seed.cmake: -D${v}=... is required")
  endif()
endforeach()
get_filename_component(name "${SCENARIO_FILE}" NAME_WE)
file(READ "${SCENARIO_FILE}" SCENARIO)
set(staged "${OUT}/../staging/${name}.toml")
configure_file("${TEMPLATE}" "${staged}" @ONLY)
set(CONFIG "${staged}")
set(VEHICLE ground)
set(GNSS_LATENCY_S 0)
include("${CMAKE_CURRENT_LIST_DIR}/record_flight.cmake")
