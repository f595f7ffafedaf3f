insd_add_test(test_replay SOURCES replay_source_test.cpp LIBS insd_replay_core TIMEOUT 300)
insd_add_test(test_recorder SOURCES recorder_test.cpp nmea_writer_test.cpp
  LIBS insd_recorder_core insd_replay_core insd_eval TIMEOUT 300)
