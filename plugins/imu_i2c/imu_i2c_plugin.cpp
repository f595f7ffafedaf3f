// imu_i2c source plugin: IMU chips on a Linux i2c-dev bus (ITG-3200, ADXL345, LSM303DLM, MPU-9250 +
// AK8963) and an optional barometer (BMP280, BMP388, MS5611). A thin adapter: options -> I2cSourceConfig, open the bus, probe, then the paced loop of
// libs/imu_io. Nothing is opened before run() (configure only reads options).
#include <spdlog/spdlog.h>

#include "insd/imu_io/i2c_acquisition.hpp"
#include "insd/imu_io/i2c_config.hpp"
#include "insd/imu_io/linux_i2c.hpp"
#include "insd/fixed_name.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {
namespace {

class ImuI2cSource final : public Source {
 public:
  Status configure(const PluginConfig& config) override {
    name_ = std::string(config.instance_name);
    return parse_i2c_source_config(config.options, config_);
  }

  // The configured IMU chip, so that the estimators' noise defaults are its datasheet's.
  SiteInfo site_info() const override {
    SiteInfo site;
    copy_name(site.imu_model, config_.imu_model);
    return site;
  }

  Status run(SourceContext& ctx) override {
    std::string error;
    if (!bus_.open(config_.bus, config_.mode, error)) return Status::error(name_ + ": cannot open I2C bus " + error);
    I2cImuSampler sampler;
    if (Status s = sampler.open(bus_, config_.devices, config_.timing); !s) return Status::error(name_ + ": " + s.message());
    if (config_.baro) {
      if (Status s = sampler.open_baro(*config_.baro); !s) return Status::error(name_ + ": " + s.message());
      spdlog::info("{}: barometer {} at {} 0x{:02x}: {:.2f} Hz", name_, config_.baro->chip, config_.bus,
                   sampler.baro_applied().address, sampler.baro_applied().rate_hz);
    }
    for (std::size_t i = 0; i < sampler.device_count(); ++i) {
      const ChipSettings& a = sampler.applied(i);
      spdlog::info("{}: {} at {} 0x{:02x}: {:.2f} Hz, low-pass {:.1f} Hz", name_, config_.devices[i].chip,
                   config_.bus, a.address, a.rate_hz, a.lpf_hz);
    }
    Status result = run_i2c_acquisition(ctx, sampler, config_);
    bus_.close();
    return result;
  }

 private:
  std::string name_;
  I2cSourceConfig config_;
  LinuxI2cTransport bus_;
};

}  // namespace
}  // namespace insd::imu_io

INSD_REGISTER_PLUGIN(kSource, insd::imu_io::ImuI2cSource, "imu_i2c", "1.0",
                     "IMU chips on a Linux I2C bus (ITG-3200, ADXL345, LSM303DLM, MPU-9250/AK8963; barometer BMP280, BMP388, MS5611)",
                     insd::imu_io::kI2cSourceOptions)
