insd_add_test(test_imu_can
  SOURCES protocol_test.cpp assembler_test.cpp mbed_clock_test.cpp socketpair_test.cpp candump_test.cpp
          can_config_test.cpp
  LIBS insd_imu_io
  TIMEOUT 60)
