insd_add_library(insd_runtime
  SOURCES src/deadline_monitor.cpp src/realtime.cpp src/calibrator.cpp src/supervisor.cpp
          src/channels.cpp src/estimator_stage.cpp src/service.cpp
  LIBS insd_navmath insd_config insd_loader spdlog::spdlog Threads::Threads)
