# Runtime tests. CONCURRENCY tests also run in the ThreadSanitizer build (make test-tsan): the
# rings on their own, and the whole service pipeline with its threads.
insd_add_test(test_ring SOURCES ring_test.cpp CONCURRENCY LIBS insd_interfaces)
target_include_directories(test_ring PRIVATE ${CMAKE_SOURCE_DIR}/runtime/core/include)

# Plugins only these tests use, kept out of the real plugin folder.
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
insd_add_plugin_module(test_imu_source SOURCES plugins/test_imu_source.cpp OUTPUT_NAME insd_test_imu DIR ${test_plugin_dir})
insd_add_plugin_module(test_gyro_estimator SOURCES plugins/test_gyro_estimator.cpp OUTPUT_NAME insd_test_gyro DIR ${test_plugin_dir})
# The same estimator under a second name, to be a fallback (a fallback must differ from the primary).
insd_add_plugin_module(test_gyro2_estimator SOURCES plugins/test_gyro_estimator.cpp OUTPUT_NAME insd_test_gyro2 DIR ${test_plugin_dir})
target_compile_definitions(test_gyro2_estimator PRIVATE TEST_ESTIMATOR_NAME="test_gyro2")

# A sink's ring and its Diagnostics beside it (two threads, so also under TSan); the runtime's
# bounded thread stacks (not under TSan, which enlarges every stack by its own TLS).
insd_add_test(test_sink_channel SOURCES sink_channel_test.cpp LIBS insd_runtime CONCURRENCY)

insd_add_test(test_service SOURCES service_test.cpp LIBS insd_runtime CONCURRENCY TIMEOUT 300)
target_compile_definitions(test_service PRIVATE TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(test_service test_imu_source test_gyro_estimator test_gyro2_estimator)

if(INSD_CONCURRENCY_ONLY)
  return()
endif()

insd_add_test(test_thread SOURCES thread_test.cpp LIBS insd_runtime)

insd_add_test(test_deadline_monitor SOURCES deadline_monitor_test.cpp LIBS insd_runtime)
insd_add_test(test_supervisor SOURCES supervisor_test.cpp LIBS insd_runtime)
insd_add_test(test_reset_counter SOURCES reset_counter_test.cpp LIBS insd_runtime)

# Counts heap allocations on the estimator thread (replaces global operator new).
insd_add_test(test_realtime_alloc SOURCES realtime_alloc_test.cpp LIBS insd_runtime TIMEOUT 300)
target_compile_definitions(test_realtime_alloc PRIVATE TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(test_realtime_alloc test_imu_source test_gyro_estimator)

# The published UTC: its one mapping, and through the service against the simulator's truth and a
# replayed receiver's declared latency (real sim, replay, ekf and complementary plugins, lockstep).
insd_add_test(test_utc_service SOURCES utc_mapping_test.cpp utc_service_test.cpp LIBS insd_runtime insd_sim
  TIMEOUT 300)
# The in-process harness of tests/reliability (its plugin folder is not used here).
target_compile_definitions(test_utc_service PRIVATE RELIABILITY_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/reliability/plugins")
add_dependencies(test_utc_service insd_plugin_sim insd_plugin_replay insd_plugin_ekf insd_plugin_complementary)

# Renamed keys ("seed" names the paper) are refused naming their new names (real sim and ekf).
insd_add_test(test_renamed_keys SOURCES renamed_keys_test.cpp LIBS insd_runtime TIMEOUT 60)
add_dependencies(test_renamed_keys insd_plugin_sim insd_plugin_ekf)
