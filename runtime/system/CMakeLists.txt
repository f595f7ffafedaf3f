# insd_system: what insd needs from the board it runs on: systemd notification (sd_notify) and
# `insd --check-system`, which reports whether the configured set-up can run here.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

insd_add_library(insd_system
  SOURCES src/systemd_notifier.cpp src/host_probe.cpp src/realtime_check.cpp src/kernel_check.cpp
          src/device_check.cpp src/system_check.cpp
  LIBS insd_config PkgConfig::LIBSYSTEMD)
target_include_directories(insd_system PRIVATE src)
