// A source for the runtime's own tests: a level, slowly yawing IMU, at a chosen rate, either paced
// in real time or as fast as possible (lockstep). Its records are exactly reproducible.
#include <time.h>

#include <cmath>

#include "insd/plugin.hpp"

namespace {

constexpr insd::OptionSpec kOptions[] = {
    {.key = "rate_hz", .type = insd::OptionType::kFloat, .default_toml = "100.0", .meaning = "IMU rate", .min = 1, .max = 10000},
    {.key = "samples", .type = insd::OptionType::kInteger, .default_toml = "1000", .meaning = "samples before the source ends (0 = never)", .min = 0},
    {.key = "fast", .type = insd::OptionType::kBool, .default_toml = "true", .meaning = "as fast as possible (lockstep) instead of real time"},
    {.key = "yaw_rate_rad_s", .type = insd::OptionType::kFloat, .default_toml = "0.1", .meaning = "constant yaw rate"},
};

class TestImuSource final : public insd::Source {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    rate_hz_ = cfg.options["rate_hz"].value_or(100.0);
    samples_ = cfg.options["samples"].value_or(std::int64_t{1000});
    fast_ = cfg.options["fast"].value_or(true);
    yaw_rate_ = cfg.options["yaw_rate_rad_s"].value_or(0.1);
    return insd::Status::ok();
  }
  bool as_fast_as_possible() const override { return fast_; }
  insd::Status run(insd::SourceContext& ctx) override {
    const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz_);
    const std::int64_t t0 = fast_ ? 1'000'000'000 : ctx.now_ns();
    for (std::int64_t i = 0; (samples_ == 0 || i < samples_) && !ctx.stop_requested(); ++i) {
      insd::ImuSample s{};
      s.t_ns = t0 + i * period_ns;
      if (!fast_) {
        const timespec ts{static_cast<time_t>(s.t_ns / 1'000'000'000), static_cast<long>(s.t_ns % 1'000'000'000)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      }
      s.gyro_rad_s = {0.0, 0.0, yaw_rate_};
      s.accel_m_s2 = {0.0, 0.0, -9.81};
      s.counter = static_cast<std::uint32_t>(i);
      s.source_id = ctx.source_id();
      ctx.push(insd::SensorRecord::of(s));
    }
    return insd::Status::ok();
  }

 private:
  double rate_hz_ = 100, yaw_rate_ = 0.1;
  std::int64_t samples_ = 1000;
  bool fast_ = true;
};

}  // namespace

INSD_REGISTER_PLUGIN(kSource, TestImuSource, "test_imu", "1.0", "runtime test IMU", kOptions)
