# The web sink end to end: Foxglove's own client (@foxglove/ws-protocol from npm, pinned by
# package-lock.json), hostile clients, and the dashboard in Debian's headless Chromium, each
# against a running insd (simulated robot, web sink on port 0, recorder beside it). Host-only: the
# aarch64 build's tests run under qemu, these need the host's node and browser (CI runs them in
# make test). deploy/install-deps.sh test installs node, npm and chromium; under CI a missing one
# fails configure rather than dropping the tests.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
# make bench: CPU and latency per client at 100 Hz (in-process server, raw WebSocket clients).
insd_add_bench(bench_web SOURCES web_bench.cpp LIBS insd_web_core)
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_program(INSD_NODE node)
find_program(INSD_NPM npm)
find_program(INSD_CHROMIUM chromium)
if(NOT INSD_NODE OR NOT INSD_NPM OR NOT INSD_CHROMIUM)
  if(DEFINED ENV{CI})
    message(FATAL_ERROR "tests/web needs node, npm and chromium (deploy/install-deps.sh test installs them)")
  endif()
  message(WARNING "tests/web left out: node, npm or chromium missing (deploy/install-deps.sh test installs them)")
  return()
endif()

# The scripts run from one folder beside their node_modules (npm ci: exactly the locked versions).
set(node_dir ${CMAKE_CURRENT_BINARY_DIR}/node)
set(scripts common.mjs foxglove_client.mjs robustness.mjs dashboard_check.mjs)
set(copies "")
foreach(f package.json package-lock.json ${scripts})
  add_custom_command(OUTPUT ${node_dir}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${node_dir}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND copies ${node_dir}/${f})
endforeach()
add_custom_command(OUTPUT ${node_dir}/node_modules/.package-lock.json
  COMMAND ${INSD_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${node_dir}
  DEPENDS ${node_dir}/package.json ${node_dir}/package-lock.json
  COMMENT "tests/web: npm ci (@foxglove/ws-protocol, ws)")
add_custom_target(web_test_node ALL DEPENDS ${copies} ${node_dir}/node_modules/.package-lock.json)

insd_add_test(test_web_channels SOURCES channels_test.cpp server_test.cpp LIBS insd_web_core TIMEOUT 60)

# 600 s: three live runs with Node.js and Chromium beside them took 74 s in release on this
# 2-core machine with three busy loops and two other builds; ASan makes insd 2-5x slower.
insd_add_test(test_web SOURCES web_test.cpp TIMEOUT 600)
target_compile_definitions(test_web PRIVATE INSD_NODE="${INSD_NODE}" INSD_CHROMIUM="${INSD_CHROMIUM}"
  INSD_WEB_NODE_DIR="${node_dir}" INSD_WEB_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(test_web web_test_node insd insd_plugin_web insd_plugin_sim insd_plugin_recorder insd_plugin_ekf
  insd_plugin_complementary)
