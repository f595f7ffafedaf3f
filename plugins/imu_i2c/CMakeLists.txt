insd_add_plugin(imu_i2c SOURCES imu_i2c_plugin.cpp LIBS insd_imu_io)
