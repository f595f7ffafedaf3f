insd_add_test(test_imu_can
  SOURCES protocol_test.cpp assembler_test.cpp mbed_clock_test.cpp socketpair_test.cpp candump_test.cpp
          can_config_test.cpp plugin_test.cpp
  LIBS insd_imu_io insd_config ${CMAKE_DL_LIBS}
  TIMEOUT 60)
# plugin_test.cpp loads the built plugins.
if(TARGET test_imu_can AND TARGET insd_plugin_imu_can)
  add_dependencies(test_imu_can insd_plugin_imu_can insd_plugin_imu_i2c)
endif()

insd_add_bench(bench_imu_can SOURCES bench_imu_can.cpp LIBS insd_imu_io)
