# Records one simulated UAV flight as an ASL data set (cmake -P, called by the uav_flights target):
#   -DINSD=<bin/insd> -DPLUGINS=<lib/insd/plugins> -DCONFIG=<flights/NAME.toml> -DOUT=<folder>
#   [-DEXEC_WRAPPER="qemu-aarch64 -L /"]  (an emulator to run a cross-built insd with)
# The flight config's recorder path is @OUT@; the recorder writes imu0/, mag0/, gnss0/nmea.log,
# state_groundtruth_estimate0/ and dataset.toml, to which this adds what the recorder cannot know:
# vehicle = "multirotor" (the replaying estimator's motion model) and the GNSS log's UTC start.
foreach(v INSD PLUGINS CONFIG OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "record_flight.cmake: -D${v}=... is required")
  endif()
endforeach()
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
file(STRINGS "${CONFIG}" utc REGEX "^start_utc *=")
string(REGEX REPLACE "^start_utc *= *\"([^\"]*)\".*" "\\1" utc "${utc}")
string(SUBSTRING "${text}" 0 ${at} head)
string(SUBSTRING "${text}" ${at} -1 tail)
file(WRITE "${OUT}/dataset.toml"
     "${head}vehicle = \"multirotor\"\ngnss_time_utc_start = \"${utc}\"\n${tail}")
message(STATUS "${name}: ${OUT}")
