# Failover with the real estimators: the built ekf and complementary plugins, loaded through the
# runtime's loader, under the runtime's Supervisor, fed by the synthetic IMU of tests/attitude.
if(INSD_CONCURRENCY_ONLY)
  return()  # no concurrency test here; the TSan build configures only those
endif()
insd_add_test(test_failover SOURCES failover_test.cpp LIBS insd_runtime insd_config insd_loader)
target_include_directories(test_failover PRIVATE ${CMAKE_SOURCE_DIR}/tests/attitude)
add_dependencies(test_failover insd_plugin_ekf insd_plugin_complementary)

# The handed-over fallback on the simulated multirotor of config/sim-uav.toml (issue 17, item 4).
insd_add_test(test_uav_handover SOURCES uav_handover_test.cpp LIBS insd_runtime insd_config insd_loader)
target_compile_definitions(test_uav_handover PRIVATE INSD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_uav_handover insd_plugin_sim insd_plugin_ekf insd_plugin_complementary)
