# Estimator state kept across restarts: the file format, the atomic write, the keeper the
# service drives (its own library, so its tests do not need the whole runtime).
insd_add_library(insd_state
  SOURCES src/state_store.cpp src/state_keeper.cpp
  LIBS insd_config insd_loader spdlog::spdlog)
insd_add_library(insd_runtime
  SOURCES src/deadline_monitor.cpp src/realtime.cpp src/calibrator.cpp src/supervisor.cpp
          src/channels.cpp src/estimator_stage.cpp src/service.cpp
          src/record_check.cpp src/stream_health.cpp src/guarded_estimator.cpp src/sink_worker.cpp
          src/accounting.cpp src/sink_slot.cpp src/thread.cpp src/process_setup.cpp
  LIBS insd_state insd_navmath insd_config insd_loader spdlog::spdlog Threads::Threads)
