# Records one simulated UAV flight as an ASL data set (cmake -P, called by the uav_flights target):
#   -DINSD=<bin/insd> -DPLUGINS=<lib/insd/plugins> -DCONFIG=<flights/NAME.toml> -DOUT=<folder>
#   [-DEXEC_WRAPPER="qemu-aarch64 -L /"]  (an emulator to run a cross-built insd with)
#   [-DVEHICLE=ground]  (the data set's vehicle; default multirotor; record_seed.cmake sets ground)
#   [-DGNSS_LATENCY_S=0]  (declared as the data set's gnss_latency_s: the sim stamps each fix at its
#                          epoch, sim_source.cpp, which the recorder's nmea.log does not say)
# The flight config's recorder path is @OUT@; the recorder writes imu0/, mag0/, gnss0/nmea.log,
# state_groundtruth_estimate0/ and dataset.toml, to which this adds what the recorder cannot know:
# vehicle = "multirotor" (the replaying estimator's motion model) and the GNSS log's UTC start.
foreach(v INSD PLUGINS CONFIG OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "record_flight.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT DEFINED VEHICLE)
  set(VEHICLE multirotor)
endif()
get_filename_component(name "${CONFIG}" NAME_WE)
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
set(config "${OUT}/../${name}.toml")
configure_file("${CONFIG}" "${config}" @ONLY)
set(ENV{INSD_PLUGIN_PATH} "${PLUGINS}")
separate_arguments(wrapper UNIX_COMMAND "${EXEC_WRAPPER}")
execute_process(COMMAND ${wrapper} "${INSD}" --config "${config}" --allow-unsafe-config
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "insd failed (${rc}) on ${config}:\n${out}")
endif()
file(READ "${OUT}/dataset.toml" text)
string(FIND "${text}" "\n[origin]" at)
if(at LESS 0)
  message(FATAL_ERROR "${OUT}/dataset.toml has no [origin] table")
endif()
# The simulator's UTC is start_utc at its own t = 0, which a lockstep run stamps as data set time
# 1 s (SimSource::kLockstepBase_ns), while gnss_time_utc_start is the UTC of data set time 0: one
# second earlier. Flight configs give start_utc with a seconds field of at least 1 so the
# subtraction needs no carry.
file(STRINGS "${CONFIG}" utc REGEX "^start_utc *=")
string(REGEX REPLACE "^start_utc *= *\"([^\"]*)\".*" "\\1" utc "${utc}")
if(NOT utc MATCHES "^(.*T[0-9][0-9]:[0-9][0-9]:)([0-9][0-9])Z$" OR CMAKE_MATCH_2 LESS 1)
  message(FATAL_ERROR "${CONFIG}: start_utc \"${utc}\" must be YYYY-MM-DDTHH:MM:SSZ with SS >= 01")
endif()
math(EXPR seconds "${CMAKE_MATCH_2} - 1")
if(seconds LESS 10)
  set(seconds "0${seconds}")
endif()
set(utc "${CMAKE_MATCH_1}${seconds}Z")
string(SUBSTRING "${text}" 0 ${at} head)
string(SUBSTRING "${text}" ${at} -1 tail)
set(latency "")
if(DEFINED GNSS_LATENCY_S)
  set(latency "gnss_latency_s = ${GNSS_LATENCY_S}\n")
endif()
file(WRITE "${OUT}/dataset.toml"
     "${head}vehicle = \"${VEHICLE}\"\ngnss_time_utc_start = \"${utc}\"\n${latency}${tail}")
message(STATUS "${name}: ${OUT}")
