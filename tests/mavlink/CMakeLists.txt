# MAVLink encoder and sink tests. The frames are checked by an independent decoder, node-mavlink
# from npm (pinned by package-lock.json), installed with `npm ci` into this build folder.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
# Host-only, like tests/web and tests/px4: the decoder is the host's node; the encoder is plain
# little-endian byte packing, the same code on aarch64.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_program(INSD_NPM npm REQUIRED)
find_program(INSD_NODE node REQUIRED)
set(npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
file(MAKE_DIRECTORY ${npm_dir})
add_custom_command(
  OUTPUT ${npm_dir}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${npm_dir}
  COMMAND ${INSD_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${npm_dir}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: node-mavlink for tests/mavlink")
add_custom_target(mavlink_npm DEPENDS ${npm_dir}/node_modules/.package-lock.json)

insd_add_test(test_mavlink SOURCES encoder_test.cpp gps_input_test.cpp sink_test.cpp node_decoder.cpp
              LIBS insd_mavlink insd_mavlink_sink insd_navmath TIMEOUT 120)
if(TARGET test_mavlink)
  target_compile_definitions(test_mavlink PRIVATE INSD_NODE="${INSD_NODE}"
                             INSD_MAVLINK_NODE_MODULES="${npm_dir}/node_modules"
                             INSD_MAVLINK_DECODER="${CMAKE_CURRENT_SOURCE_DIR}/decode.js")
  add_dependencies(test_mavlink mavlink_npm)
endif()

# Per-sample cost of the output on the sink thread (Google Benchmark; not run by ctest).
insd_add_bench(bench_mavlink SOURCES sink_bench.cpp LIBS insd_mavlink insd_mavlink_sink insd_navmath)

# The service in real time with its MAVLink links broken under it (spawns insd: not in cross-test).
insd_add_test(test_mavlink_service SOURCES broken_link_service_test.cpp node_decoder.cpp
              LIBS insd_dds_sink TIMEOUT 60 LABELS spawns)
if(TARGET test_mavlink_service)
  target_compile_definitions(test_mavlink_service PRIVATE INSD_NODE="${INSD_NODE}"
                             INSD_MAVLINK_NODE_MODULES="${npm_dir}/node_modules"
                             INSD_MAVLINK_DECODER="${CMAKE_CURRENT_SOURCE_DIR}/decode.js"
                             INSD_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}" INSD_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(test_mavlink_service mavlink_npm)
  insd_test_depends(test_mavlink_service insd insd_plugin_sim insd_plugin_complementary insd_plugin_mavlink
                    insd_plugin_recorder)
endif()
