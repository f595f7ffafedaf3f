# Runtime tests. The ring tests are concurrency tests (also run under ThreadSanitizer).
insd_add_test(test_ring SOURCES ring_test.cpp CONCURRENCY LIBS insd_interfaces)
target_include_directories(test_ring PRIVATE ${CMAKE_SOURCE_DIR}/runtime/core/include)

if(INSD_CONCURRENCY_ONLY)
  return()
endif()

insd_add_test(test_deadline_monitor SOURCES deadline_monitor_test.cpp LIBS insd_runtime)
insd_add_test(test_supervisor SOURCES supervisor_test.cpp LIBS insd_runtime)

# Plugins only these tests use, kept out of the real plugin folder.
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
foreach(p test_imu_source test_gyro_estimator)
  add_library(${p} MODULE plugins/${p}.cpp)
  insd_target_defaults(${p})
  string(REPLACE "_source" "" short ${p})
  string(REPLACE "_estimator" "" short ${short})
  string(REPLACE "test_" "" short ${short})
  set_target_properties(${p} PROPERTIES OUTPUT_NAME insd_test_${short} PREFIX lib
    LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir} CXX_VISIBILITY_PRESET hidden)
endforeach()

# The same estimator under a second name, to be a fallback (a fallback must differ from the primary).
add_library(test_gyro2_estimator MODULE plugins/test_gyro_estimator.cpp)
insd_target_defaults(test_gyro2_estimator)
target_compile_definitions(test_gyro2_estimator PRIVATE TEST_ESTIMATOR_NAME="test_gyro2")
set_target_properties(test_gyro2_estimator PROPERTIES OUTPUT_NAME insd_test_gyro2 PREFIX lib
  LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir} CXX_VISIBILITY_PRESET hidden)

insd_add_test(test_service SOURCES service_test.cpp LIBS insd_runtime TIMEOUT 300)
target_compile_definitions(test_service PRIVATE TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(test_service test_imu_source test_gyro_estimator test_gyro2_estimator)

# Counts heap allocations on the estimator thread (replaces global operator new).
insd_add_test(test_realtime_alloc SOURCES realtime_alloc_test.cpp LIBS insd_runtime TIMEOUT 300)
target_compile_definitions(test_realtime_alloc PRIVATE TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(test_realtime_alloc test_imu_source test_gyro_estimator)
