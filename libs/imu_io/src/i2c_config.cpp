#include "insd/imu_io/i2c_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <vector>

#include "insd/imu_noise_presets.hpp"
#include "insd/option_view.hpp"

namespace insd::imu_io {
namespace {

std::uint8_t roles_of(std::string_view role, std::uint8_t chip_roles) {
  if (role == "gyro") return kRoleGyro;
  if (role == "accel") return kRoleAccel;
  if (role == "mag") return kRoleMag;
  if (role == "imu") return kRoleGyro | kRoleAccel;
  return chip_roles;  // "all"
}

// The preset name (imu_noise_presets.hpp) of the chips that supply the gyro and the accelerometer:
// one chip's own name (mpu9250), the seed's pair (itg3200-adxl345), else "" (unknown).
std::string imu_model_of(const std::vector<DeviceSpec>& devices) {
  std::string gyro, accel;
  for (const DeviceSpec& d : devices) {
    if (d.roles & kRoleGyro) gyro = d.chip;
    if (d.roles & kRoleAccel) accel = d.chip;
  }
  const std::string name = gyro == accel ? gyro : gyro + "-" + accel;
  return imu_noise_preset(name) ? name : std::string();
}

}  // namespace

Status parse_i2c_source_config(const toml::table& options, I2cSourceConfig& out) {
  // Every value the given one or the declared default; the runtime validated types and ranges.
  const Options o(options, kI2cSourceOptions);
  out = {};
  out.bus = o.text("bus");
  out.mode = o.text("transfer") == "rdwr" ? I2cMode::kRdwr : I2cMode::kSmbus;
  const double rate_hz = o.number("rate_hz");
  out.timing.rate_hz = rate_hz;
  out.timing.max_retries = static_cast<int>(o.integer("max_retries"));
  out.timing.retry_backoff_ns = std::llround(o.number("retry_backoff_us") * 1e3);
  out.timing.stale_after_ticks = static_cast<std::uint32_t>(std::max(1.0, std::ceil(o.number("stale_after_s") * rate_hz)));
  out.timing.reprobe_ticks = static_cast<std::uint32_t>(std::max(1.0, std::ceil(o.number("reprobe_interval_s") * rate_hz)));
  out.stats_interval_s = o.number("stats_interval_s");

  const std::vector<Options> devices = o.has("devices") ? o.tables("devices") : std::vector<Options>{};
  if (devices.empty()) return Status::error("imu_i2c: `devices` must list at least one chip");
  std::uint8_t covered = 0;
  bool have_mpu9250 = false;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const Options& t = devices[i];
    const std::string at = fmt::format("imu_i2c: devices[{}]", i);
    DeviceSpec d;
    d.chip = t.text("chip");
    const auto chip = make_chip(d.chip);  // one of the declared choices: each has its driver
    if (!chip) return Status::error(fmt::format("{}: unknown chip '{}' (known: {})", at, d.chip, kChipChoices));
    const std::string role = t.text("role");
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
    d.settings.address = static_cast<std::uint8_t>(t.integer("address"));
    // Declared with no default: each falls back to what the chip driver or the source decides.
    const bool is_mag = d.roles == kRoleMag;
    d.settings.rate_hz = t.maybe_number("rate_hz").value_or(is_mag ? 0.0 : rate_hz);
    d.settings.lpf_hz = t.maybe_number("lpf_hz").value_or(0.0);
    d.settings.gyro_range_dps = t.maybe_number("gyro_range_dps").value_or(0.0);
    d.settings.accel_range_g = t.maybe_number("accel_range_g").value_or(0.0);
    d.settings.mag_range_uT = t.maybe_number("mag_range_uT").value_or(0.0);
    const std::vector<std::string> axes = t.texts("axes");  // length 3, declared
    const std::array<std::string_view, 3> names{axes.at(0), axes.at(1), axes.at(2)};
    std::string error;
    if (!AxisMap::parse(names, d.axes, error)) return Status::error(at + ": " + error);
    out.devices.push_back(std::move(d));
  }
  // An optional table (declared with no default): present or not.
  if (const toml::node* node = o.node("baro"); node != nullptr && node->as_table() != nullptr) {
    const Options b(*node->as_table(), kI2cBaroOptions);
    BaroSpec baro;
    baro.chip = b.text("chip");
    if (!make_baro_chip(baro.chip))
      return Status::error(fmt::format("imu_i2c: baro: unknown chip '{}' (known: {})", baro.chip, kBaroChipChoices));
    baro.settings.address = static_cast<std::uint8_t>(b.integer("address"));
    for (const DeviceSpec& d : out.devices)
      if (d.settings.address == baro.settings.address)
        return Status::error(fmt::format("imu_i2c: baro: address 0x{:02x} is already the {}'s", static_cast<unsigned>(baro.settings.address), d.chip));
    baro.settings.rate_hz = std::min(b.number("rate_hz"), rate_hz);
    out.baro = std::move(baro);
  }
  if (!(covered & kRoleGyro)) return Status::error("imu_i2c: no device supplies the gyro");
  if (!(covered & kRoleAccel)) return Status::error("imu_i2c: no device supplies the accelerometer");
  out.imu_model = imu_model_of(out.devices);
  return Status::ok();
}

}  // namespace insd::imu_io
