# insd_imu_io: sensor I/O shared by the imu_i2c and imu_can plugins and their tests: I2C transport,
# chip drivers and acquisition; the mbed CAN protocol assembly, SocketCAN and candump readers.
insd_add_library(insd_imu_io
  SOURCES
    src/linux_i2c.cpp src/make_chip.cpp src/itg3200.cpp src/adxl345.cpp src/lsm303dlm.cpp
    src/mpu9250.cpp src/i2c_sampler.cpp src/i2c_config.cpp src/i2c_acquisition.cpp
    src/baro_compensation.cpp src/bmp280.cpp src/bmp388.cpp src/ms5611.cpp
    src/can_frame_reader.cpp src/socketcan.cpp src/candump.cpp src/mbed_clock.cpp src/mbed_assembler.cpp
    src/can_config.cpp src/can_acquisition.cpp
  LIBS spdlog::spdlog Threads::Threads)
