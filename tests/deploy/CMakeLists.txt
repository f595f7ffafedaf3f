# Deployment tests: the insd_system library (systemd notification, --check-system), the systemd
# unit (systemd-analyze verify) and the .deb package (installed into a scratch root and run).
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
insd_add_test(test_systemd_notifier SOURCES systemd_notifier_test.cpp LIBS insd_system TIMEOUT 60)
insd_add_test(test_system_check SOURCES system_check_test.cpp LIBS insd_system TIMEOUT 60)
target_include_directories(test_system_check PRIVATE ${CMAKE_SOURCE_DIR}/runtime/system/src)
insd_add_test(test_systemd_unit SOURCES systemd_unit_test.cpp TIMEOUT 60)
if(TARGET insd)
  add_dependencies(test_systemd_unit insd)
endif()
# Runs cpack on this build tree: everything installable must be built first (it is, in `make test`
# and `make cross`). In the cross build it checks the arm64 package, its insd run under qemu.
insd_add_test(test_deb_package SOURCES deb_package_test.cpp LABELS package TIMEOUT 300)
if(TARGET insd)
  add_dependencies(test_deb_package insd)
endif()
# The watchdog through the insd binary, with tests/reliability's misbehaving source.
insd_add_test(test_watchdog SOURCES watchdog_test.cpp TIMEOUT 120)
if(TARGET test_watchdog)
  target_compile_definitions(test_watchdog PRIVATE RELIABILITY_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/reliability/plugins")
  target_include_directories(test_watchdog PRIVATE ${CMAKE_SOURCE_DIR}/tests/e2e)
  add_dependencies(test_watchdog insd reliability_fault_source reliability_steady_estimator)
endif()
