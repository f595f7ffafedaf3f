// imu_can source plugin: the mbed's IMU frames (interfaces/can/insd_mbed.dbc) from a SocketCAN
// interface, or from a candump log recorded on the robot. A thin adapter: options ->
// CanSourceConfig, open the transport in run(), then the loop of libs/imu_io.
#include <filesystem>

#include "insd/imu_io/can_acquisition.hpp"
#include "insd/imu_io/can_config.hpp"
#include "insd/imu_io/candump.hpp"
#include "insd/imu_io/mbed_assembler.hpp"
#include "insd/imu_io/socketcan.hpp"
#include "insd/fixed_name.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {
namespace {

class ImuCanSource final : public Source {
 public:
  Status configure(const PluginConfig& config) override {
    name_ = std::string(config.instance_name);
    if (Status s = parse_can_source_config(config.options, config_); !s) return s;
    // A relative log path is relative to the config file, like every other path in it.
    if (config_.replay && !config.config_path.empty() && std::filesystem::path(config_.log_file).is_relative())
      config_.log_file = (std::filesystem::path(config.config_path).parent_path() / config_.log_file).string();
    return Status::ok();
  }

  bool as_fast_as_possible() const override { return config_.replay && config_.replay_speed <= 0.0; }

  // The configured IMU chip, so that the estimators' noise defaults are its datasheet's.
  SiteInfo site_info() const override {
    SiteInfo site;
    copy_name(site.imu_model, config_.imu_model);
    return site;
  }

  Status run(SourceContext& ctx) override {
    MbedFrameAssembler assembler;
    if (config_.replay) {
      CandumpSource source(config_.log_file, config_.replay_speed);
      if (!source.open()) return Status::error(name_ + ": " + source.error());
      return run_can_acquisition(ctx, source, assembler, config_);
    }
    SocketCanSource source(config_.interface, config_.reopen_interval_ms);
    if (!source.open()) return Status::error(name_ + ": " + source.error());
    return run_can_acquisition(ctx, source, assembler, config_);
  }

 private:
  std::string name_;
  CanSourceConfig config_;
};

}  // namespace
}  // namespace insd::imu_io

INSD_REGISTER_PLUGIN(kSource, insd::imu_io::ImuCanSource, "imu_can", "1.0",
                     "IMU (and barometer) samples from the mbed over CAN (SocketCAN or a candump log)",
                     insd::imu_io::kCanSourceOptions)
