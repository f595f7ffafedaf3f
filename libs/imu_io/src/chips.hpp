// Factories of the individual drivers (private to the library; users call make_chip()).
#pragma once

#include <memory>

#include "insd/imu_io/baro_chip.hpp"
#include "insd/imu_io/imu_chip.hpp"

namespace insd::imu_io {

std::unique_ptr<ImuChip> make_itg3200();
std::unique_ptr<ImuChip> make_adxl345();
std::unique_ptr<ImuChip> make_lsm303dlm_accel();
std::unique_ptr<ImuChip> make_lsm303dlm_mag();
std::unique_ptr<ImuChip> make_mpu9250();
std::unique_ptr<ImuChip> make_ak8963();

std::unique_ptr<BaroChip> make_bmp280();
std::unique_ptr<BaroChip> make_bmp388();
std::unique_ptr<BaroChip> make_ms5611();

}  // namespace insd::imu_io
