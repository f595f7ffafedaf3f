insd_add_test(test_imu_i2c
  SOURCES chip_drivers_test.cpp baro_drivers_test.cpp i2c_sampler_test.cpp i2c_config_test.cpp
  LIBS insd_imu_io
  TIMEOUT 60)
