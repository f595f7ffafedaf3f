#include "insd/imu_io/i2c_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace insd::imu_io {
namespace {

std::uint8_t roles_of(std::string_view role, std::uint8_t chip_roles) {
  if (role == "gyro") return kRoleGyro;
  if (role == "accel") return kRoleAccel;
  if (role == "mag") return kRoleMag;
  if (role == "imu") return kRoleGyro | kRoleAccel;
  return chip_roles;  // "all"
}

}  // namespace

Status parse_i2c_source_config(const toml::table& options, I2cSourceConfig& out) {
  out = {};
  out.bus = options["bus"].value_or(std::string("/dev/i2c-1"));
  out.mode = options["transfer"].value_or(std::string("smbus")) == "rdwr" ? I2cMode::kRdwr : I2cMode::kSmbus;
  const double rate_hz = options["rate_hz"].value_or(100.0);
  out.timing.rate_hz = rate_hz;
  out.timing.max_retries = static_cast<int>(options["max_retries"].value_or(std::int64_t{3}));
  out.timing.retry_backoff_ns = std::llround(options["retry_backoff_us"].value_or(100.0) * 1e3);
  out.timing.stale_after_ticks = static_cast<std::uint32_t>(std::max(1.0, std::ceil(options["stale_after_s"].value_or(0.1) * rate_hz)));
  out.timing.reprobe_ticks = static_cast<std::uint32_t>(std::max(1.0, std::ceil(options["reprobe_interval_s"].value_or(1.0) * rate_hz)));
  out.stats_interval_s = options["stats_interval_s"].value_or(10.0);

  const toml::array* devices = options["devices"].as_array();
  if (!devices || devices->empty()) return Status::error("imu_i2c: `devices` must list at least one chip");
  std::uint8_t covered = 0;
  bool have_mpu9250 = false;
  for (std::size_t i = 0; i < devices->size(); ++i) {
    const toml::table* t = (*devices)[i].as_table();
    const std::string at = fmt::format("imu_i2c: devices[{}]", i);
    if (!t) return Status::error(at + " is not a table");
    DeviceSpec d;
    d.chip = (*t)["chip"].value_or(std::string());
    const auto chip = make_chip(d.chip);
    if (!chip) return Status::error(fmt::format("{}: unknown chip '{}' (known: {})", at, d.chip, kChipChoices));
    const auto address = (*t)["address"].value<std::int64_t>();
    if (!address || *address < 0x03 || *address > 0x77) return Status::error(at + ": `address` must be a 7-bit address 0x03..0x77");
    const std::string role = (*t)["role"].value_or(std::string("all"));
    d.roles = roles_of(role, chip->roles());
    if ((d.roles & chip->roles()) != d.roles)
      return Status::error(fmt::format("{}: a {} cannot be the {} (it measures {}{}{})", at, d.chip, role,
                                       chip->roles() & kRoleGyro ? "gyro " : "", chip->roles() & kRoleAccel ? "accel " : "",
                                       chip->roles() & kRoleMag ? "mag" : ""));
    if (d.roles & covered) return Status::error(fmt::format("{}: role '{}' is already supplied by an earlier device", at, role));
    covered |= d.roles;
    if (d.chip == "mpu9250") have_mpu9250 = true;
    if (d.chip == "ak8963" && !have_mpu9250)
      return Status::error(at + ": the ak8963 sits behind the mpu9250's I2C bypass: list the mpu9250 first");
    d.settings.address = static_cast<std::uint8_t>(*address);
    const bool is_mag = d.roles == kRoleMag;
    d.settings.rate_hz = (*t)["rate_hz"].value_or(is_mag ? 0.0 : rate_hz);
    d.settings.lpf_hz = (*t)["lpf_hz"].value_or(0.0);
    d.settings.gyro_range_dps = (*t)["gyro_range_dps"].value_or(0.0);
    d.settings.accel_range_g = (*t)["accel_range_g"].value_or(0.0);
    d.settings.mag_range_uT = (*t)["mag_range_uT"].value_or(0.0);
    if (const toml::array* axes = (*t)["axes"].as_array()) {
      if (axes->size() != 3) return Status::error(at + ": `axes` needs three names");
      std::array<std::string_view, 3> names{};
      for (std::size_t k = 0; k < 3; ++k) {
        const auto* s = (*axes)[k].as_string();
        if (!s) return Status::error(at + ": `axes` entries are strings like \"-y\"");
        names[k] = s->get();
      }
      std::string error;
      if (!AxisMap::parse(names, d.axes, error)) return Status::error(at + ": " + error);
    }
    out.devices.push_back(std::move(d));
  }
  if (const toml::table* b = options["baro"].as_table()) {
    BaroSpec baro;
    baro.chip = (*b)["chip"].value_or(std::string());
    if (!make_baro_chip(baro.chip))
      return Status::error(fmt::format("imu_i2c: baro: unknown chip '{}' (known: {})", baro.chip, kBaroChipChoices));
    const auto address = (*b)["address"].value<std::int64_t>();
    if (!address || *address < 0x03 || *address > 0x77) return Status::error("imu_i2c: baro: `address` must be a 7-bit address 0x03..0x77");
    baro.settings.address = static_cast<std::uint8_t>(*address);
    for (const DeviceSpec& d : out.devices)
      if (d.settings.address == baro.settings.address)
        return Status::error(fmt::format("imu_i2c: baro: address 0x{:02x} is already the {}'s", *address, d.chip));
    baro.settings.rate_hz = std::min((*b)["rate_hz"].value_or(25.0), rate_hz);
    out.baro = std::move(baro);
  }
  if (!(covered & kRoleGyro)) return Status::error("imu_i2c: no device supplies the gyro");
  if (!(covered & kRoleAccel)) return Status::error("imu_i2c: no device supplies the accelerometer");
  return Status::ok();
}

}  // namespace insd::imu_io
