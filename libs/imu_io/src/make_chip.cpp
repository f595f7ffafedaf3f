#include "chips.hpp"

namespace insd::imu_io {

std::unique_ptr<ImuChip> make_chip(std::string_view name) {
  if (name == "itg3200") return make_itg3200();
  if (name == "adxl345") return make_adxl345();
  if (name == "lsm303dlm_accel") return make_lsm303dlm_accel();
  if (name == "lsm303dlm_mag") return make_lsm303dlm_mag();
  if (name == "mpu9250") return make_mpu9250();
  if (name == "ak8963") return make_ak8963();
  return nullptr;
}

std::unique_ptr<BaroChip> make_baro_chip(std::string_view name) {
  if (name == "bmp280") return make_bmp280();
  if (name == "bmp388") return make_bmp388();
  if (name == "ms5611") return make_ms5611();
  return nullptr;
}

}  // namespace insd::imu_io
