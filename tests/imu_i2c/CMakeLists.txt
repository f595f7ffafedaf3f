insd_add_test(test_imu_i2c
  SOURCES chip_drivers_test.cpp baro_drivers_test.cpp i2c_sampler_test.cpp i2c_config_test.cpp
  LIBS insd_imu_io
  TIMEOUT 60)

# The I2C_RDWR transfer mode of the Linux transport, against the chip models through a fake
# i2c-dev node at the ioctl level (i2c-stub in tests/vm speaks SMBus only). Its own binary: it
# replaces the process's ioctl().
insd_add_test(test_imu_i2c_rdwr
  SOURCES linux_i2c_rdwr_test.cpp fake_i2c_dev.cpp
  LIBS insd_imu_io
  TIMEOUT 60)
