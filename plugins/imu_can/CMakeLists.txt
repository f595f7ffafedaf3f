insd_add_plugin(imu_can SOURCES imu_can_plugin.cpp LIBS insd_imu_io)
