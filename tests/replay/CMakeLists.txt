insd_add_test(test_replay SOURCES replay_source_test.cpp LIBS insd_replay_core TIMEOUT 300)
