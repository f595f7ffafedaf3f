# Estimator state persistence across restarts (issue #11, "Restart").
insd_add_test(test_state_store SOURCES state_store_test.cpp LIBS insd_state CONCURRENCY)
