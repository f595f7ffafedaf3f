// An estimator that misbehaves on purpose, for the reliability tests: integrates the gyro's
// yaw rate (like test_gyro) and, from IMU sample `fault_at` on (for `fault_samples` samples,
// 0 = for ever), throws in on_imu or output, or outputs NaN. Built twice: "fault_est" and, as a
// well-behaved fallback, "steady_est".
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "../../support/gyro_yaw.hpp"
#include "insd/plugin.hpp"

#ifndef FAULT_ESTIMATOR_NAME
#define FAULT_ESTIMATOR_NAME "fault_est"
#endif

namespace {

constexpr insd::OptionSpec kOptions[] = {
    {.key = "fault", .type = insd::OptionType::kEnum, .default_toml = "\"none\"",
     .meaning = "what goes wrong", .choices = "none|throw_on_imu|throw_in_output|nan_output"},
    {.key = "fault_at", .type = insd::OptionType::kInteger, .default_toml = "0", .meaning = "first faulty IMU sample", .min = 0},
    {.key = "fault_samples", .type = insd::OptionType::kInteger, .default_toml = "0", .meaning = "how long (0 = for ever)", .min = 0},
};

class FaultEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    fault_ = cfg.options["fault"].value_or(std::string("none"));
    fault_at_ = cfg.options["fault_at"].value_or(std::int64_t{0});
    fault_samples_ = cfg.options["fault_samples"].value_or(std::int64_t{0});
    return insd::Status::ok();
  }
  void on_imu(const insd::ImuSample& s) override {
    ++samples_;
    if (faulty() && fault_ == "throw_on_imu") throw std::runtime_error("matrix not invertible");
    yaw_.on_imu(s);
  }
  void on_mag(const insd::MagSample&) override {}
  void on_gnss(const insd::GnssFix&) override {}
  void output(insd::NavState& out) const override {
    if (faulty() && fault_ == "throw_in_output") throw std::logic_error("output while diverged");
    yaw_.output(out);
    if (faulty() && fault_ == "nan_output") out.q_nb[0] = std::numeric_limits<double>::quiet_NaN();
  }
  void reinitialise(const insd::NavState& from) override {
    if (std::isfinite(from.euler_rad[2])) yaw_.yaw_rad = from.euler_rad[2];
  }

 private:
  bool faulty() const {
    return samples_ > fault_at_ && (fault_samples_ == 0 || samples_ <= fault_at_ + fault_samples_);
  }
  std::string fault_ = "none";
  std::int64_t fault_at_ = 0, fault_samples_ = 0, samples_ = 0;
  insd::test::GyroYaw yaw_;
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, FaultEstimator, FAULT_ESTIMATOR_NAME, "1.0", "reliability test estimator that misbehaves", kOptions)
