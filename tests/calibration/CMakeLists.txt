# Calibration tests: synthetic fits and refusals, the BROAD trials, the simulated robot.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
insd_add_test(test_calibration_fit SOURCES mag_fit_test.cpp imu_calibration_test.cpp
  LIBS insd_calibration)
insd_add_test(test_calibration_broad SOURCES broad_mag_test.cpp LIBS insd_calibration insd_asl)
# Runs the sim plugin through the runtime in lockstep, as insd-calibrate does.
insd_add_test(test_calibration_sim SOURCES sim_calibration_test.cpp
  LIBS insd_calibrate_support insd_calibration insd_navmath TIMEOUT 300)
if(TARGET insd_plugin_sim)
  add_dependencies(test_calibration_sim insd_plugin_sim)
endif()
# insd-calibrate as a program: exit codes, stdout/--output, --plot (gnuplot-nox, deploy/install-deps.sh).
insd_add_test(test_calibration_cli SOURCES cli_test.cpp LIBS insd_config TIMEOUT 300)
if(TARGET test_calibration_cli)
  add_dependencies(test_calibration_cli insd-calibrate insd_plugin_sim)
endif()
