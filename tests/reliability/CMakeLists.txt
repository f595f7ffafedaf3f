# Faults inside the service (issue #11): plugins that throw, return errors or produce NaN; sources
# that stall, jump in time or change rate; sinks that block for ever; the rings' accounting; the
# config file's permissions. Plugins that misbehave on purpose live under plugins/.
set(reliability_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
insd_add_plugin_module(reliability_fault_source SOURCES plugins/fault_source.cpp OUTPUT_NAME insd_fault_source DIR ${reliability_plugin_dir})
insd_add_plugin_module(reliability_fault_estimator SOURCES plugins/fault_estimator.cpp OUTPUT_NAME insd_fault_est DIR ${reliability_plugin_dir})
insd_add_plugin_module(reliability_steady_estimator SOURCES plugins/fault_estimator.cpp OUTPUT_NAME insd_steady_est DIR ${reliability_plugin_dir})
target_compile_definitions(reliability_steady_estimator PRIVATE FAULT_ESTIMATOR_NAME="steady_est")
insd_add_plugin_module(reliability_blocking_sink SOURCES plugins/blocking_sink.cpp OUTPUT_NAME insd_blocking_sink DIR ${reliability_plugin_dir})
set(reliability_plugins reliability_fault_source reliability_fault_estimator
    reliability_steady_estimator reliability_blocking_sink)

# The checks on their own: no threads.
insd_add_test(test_reliability_units
  SOURCES record_check_test.cpp stream_health_test.cpp guarded_estimator_test.cpp config_safety_test.cpp
  LIBS insd_runtime)

# The whole service with misbehaving plugins, real threads (also under ThreadSanitizer).
insd_add_test(test_reliability_service
  SOURCES source_faults_test.cpp timing_faults_test.cpp estimator_faults_test.cpp sink_faults_test.cpp
  LIBS insd_runtime CONCURRENCY TIMEOUT 300)
target_compile_definitions(test_reliability_service PRIVATE RELIABILITY_PLUGIN_DIR="${reliability_plugin_dir}")
add_dependencies(test_reliability_service ${reliability_plugins})

if(INSD_CONCURRENCY_ONLY)
  return()
endif()

# The insd binary: a required source that fails, a sink that blocks through SIGTERM.
insd_add_test(test_reliability_cli SOURCES cli_faults_test.cpp TIMEOUT 300)
target_compile_definitions(test_reliability_cli PRIVATE RELIABILITY_PLUGIN_DIR="${reliability_plugin_dir}")
target_include_directories(test_reliability_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/e2e)
if(TARGET test_reliability_cli)
  add_dependencies(test_reliability_cli insd ${reliability_plugins})
endif()
