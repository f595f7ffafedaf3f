insd_add_test(test_replay SOURCES replay_source_test.cpp nmea_framing_test.cpp LIBS insd_replay_core spdlog::spdlog TIMEOUT 300)
insd_add_test(test_recorder SOURCES recorder_test.cpp nmea_writer_test.cpp
  LIBS insd_recorder_core insd_replay_core insd_eval TIMEOUT 300)
# Full disk / write errors: forks a child under RLIMIT_FSIZE.
insd_add_test(test_recorder_disk_full SOURCES recorder_disk_full_test.cpp LIBS insd_recorder_core spdlog::spdlog)
# Runs bin/insd and bin/insd-eval (skips itself when they are not built).
insd_add_test(test_replay_end_to_end SOURCES end_to_end_test.cpp LIBS insd_asl insd_navmath TIMEOUT 600)
