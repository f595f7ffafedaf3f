# End-to-end: the insd binary with the real plugins and config/default.toml.
insd_add_test(test_cli SOURCES cli_test.cpp TIMEOUT 600)
if(TARGET test_cli)
  add_dependencies(test_cli insd)
endif()

# Every documented exit code (0-5) through the binary, with the test plugins of tests/loader and
# tests/reliability for the plugins that refuse to load or fail while running.
insd_add_test(test_exit_codes SOURCES exit_codes_test.cpp TIMEOUT 300)
if(TARGET test_exit_codes)
  target_compile_definitions(test_exit_codes PRIVATE
    INSD_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/test_plugins"
    RELIABILITY_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/reliability/plugins")
  add_dependencies(test_exit_codes insd plugins insd_test_plugin_abi_mismatch reliability_fault_source
    reliability_steady_estimator)
endif()
