# Estimator state persistence across restarts (issue #11, "Restart").
# The file format, the atomic write, the seqlock (also under ThreadSanitizer).
insd_add_test(test_state_store SOURCES state_store_test.cpp state_keeper_test.cpp LIBS insd_state CONCURRENCY)

if(INSD_CONCURRENCY_ONLY)
  return()
endif()
# The service restarted with its state file: real sim, ekf and complementary plugins (lockstep).
insd_add_test(test_state_restart SOURCES restart_test.cpp LIBS insd_runtime insd_eval TIMEOUT 300)
add_dependencies(test_state_restart insd_plugin_sim insd_plugin_ekf insd_plugin_complementary)
