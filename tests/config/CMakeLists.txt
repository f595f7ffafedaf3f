# Config validation tests. They load the small test plugins built by tests/loader (from
# build/tests/test_plugins), so they never depend on the real plugins being built.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

insd_add_test(test_config
  SOURCES validate_test.cpp service_config_test.cpp describe_test.cpp option_view_test.cpp
  LIBS insd_config TIMEOUT 60)
target_compile_definitions(test_config PRIVATE
  INSD_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/test_plugins")
# Defined in tests/loader (processed later): dependencies resolve at generate time.
add_dependencies(test_config insd_test_plugin_source insd_test_plugin_estimator
  insd_test_plugin_fallback insd_test_plugin_sink insd_test_plugin_abi_mismatch)
