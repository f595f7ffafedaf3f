# The main every GoogleTest binary links (gtest_main.cpp, made by insd_add_test) and its skip
# policy; test_skip_policy runs a probe binary with skipping cases, with and without CI.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

insd_gtest_main_library(insd_gtest_main_probe ${CMAKE_CURRENT_SOURCE_DIR}/probe_allowlist.txt)
add_executable(insd_skip_probe skip_probe.cpp)
insd_target_defaults(insd_skip_probe)
target_link_libraries(insd_skip_probe PRIVATE GTest::gtest insd_gtest_main_probe)

insd_add_test(test_skip_policy SOURCES skip_policy_test.cpp TIMEOUT 60)
target_include_directories(test_skip_policy PRIVATE ${CMAKE_SOURCE_DIR}/tests/e2e)
target_compile_definitions(test_skip_policy PRIVATE SKIP_PROBE="$<TARGET_FILE:insd_skip_probe>"
  PROBE_ALLOWLIST="${CMAKE_CURRENT_SOURCE_DIR}/probe_allowlist.txt"
  EVERY_SKIPPED_LINE="${INSD_EVERY_SKIPPED_LINE}" INSD_SKIP_ALLOWLIST_FOR_TEST="${INSD_SKIP_ALLOWLIST}")
add_dependencies(test_skip_policy insd_skip_probe)
