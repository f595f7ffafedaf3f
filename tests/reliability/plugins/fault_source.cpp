// A source that misbehaves on purpose, for the reliability tests: a level IMU yawing at
// 0.1 rad/s (like test_imu) that, from sample `fault_at` for `fault_samples` samples, does one
// of the things real plugins and sensors do wrong. Paced in real time or as fast as possible.
#include <time.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "insd/plugin.hpp"

namespace {

constexpr insd::OptionSpec kOptions[] = {
    {.key = "fault", .type = insd::OptionType::kEnum, .default_toml = "\"none\"",
     .meaning = "what goes wrong",
     .choices = "none|throw_at_start|error_at_start|throw_mid_run|nan|inf|absurd|backwards|far_ahead|"
                "stall|half_rate|double_rate"},
    {.key = "rate_hz", .type = insd::OptionType::kFloat, .default_toml = "200.0", .meaning = "IMU rate", .min = 1, .max = 10000},
    {.key = "samples", .type = insd::OptionType::kInteger, .default_toml = "2000", .meaning = "samples before the source ends (0 = never)", .min = 0},
    {.key = "fast", .type = insd::OptionType::kBool, .default_toml = "true", .meaning = "as fast as possible (lockstep) instead of real time"},
    {.key = "fault_at", .type = insd::OptionType::kInteger, .default_toml = "0", .meaning = "first faulty sample", .min = 0},
    {.key = "fault_samples", .type = insd::OptionType::kInteger, .default_toml = "1", .meaning = "how many samples the fault lasts", .min = 0},
    {.key = "stall_s", .type = insd::OptionType::kFloat, .default_toml = "2.0", .meaning = "stall: how long nothing comes", .min = 0, .max = 60},
};

class FaultSource final : public insd::Source {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    fault_ = cfg.options["fault"].value_or(std::string("none"));
    rate_hz_ = cfg.options["rate_hz"].value_or(200.0);
    samples_ = cfg.options["samples"].value_or(std::int64_t{2000});
    fast_ = cfg.options["fast"].value_or(true);
    fault_at_ = cfg.options["fault_at"].value_or(std::int64_t{0});
    fault_samples_ = cfg.options["fault_samples"].value_or(std::int64_t{1});
    stall_ns_ = static_cast<std::int64_t>(cfg.options["stall_s"].value_or(2.0) * 1e9);
    return insd::Status::ok();
  }
  bool as_fast_as_possible() const override { return fast_; }

  insd::Status run(insd::SourceContext& ctx) override {
    if (fault_ == "throw_at_start") throw std::runtime_error("the device exploded");
    if (fault_ == "error_at_start") return insd::Status::error("cannot open /dev/imaginary");
    const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz_);
    const std::int64_t t0 = fast_ ? 1'000'000'000 : ctx.now_ns();
    std::int64_t shift_ns = 0;  // grows by stall_s at a stall: time moves on, nothing comes
    for (std::int64_t i = 0; (samples_ == 0 || i < samples_) && !ctx.stop_requested(); ++i) {
      const bool faulty = i >= fault_at_ && i < fault_at_ + fault_samples_;
      if (fault_ == "throw_mid_run" && i == fault_at_) throw std::runtime_error("lost the bus mid-run");
      if (fault_ == "stall" && i == fault_at_) shift_ns += stall_ns_;
      if (faulty && fault_ == "half_rate" && i % 2 == 1) continue;
      insd::ImuSample s = sample(ctx, t0 + i * period_ns + shift_ns, i);
      if (faulty) corrupt(s);
      if (!push(ctx, s)) return insd::Status::ok();
      if (faulty && fault_ == "double_rate") {
        insd::ImuSample extra = sample(ctx, s.t_ns + period_ns / 2, i);
        if (!push(ctx, extra)) return insd::Status::ok();
      }
    }
    return insd::Status::ok();
  }

 private:
  insd::ImuSample sample(const insd::SourceContext& ctx, std::int64_t t_ns, std::int64_t i) const {
    insd::ImuSample s{};
    s.t_ns = t_ns;
    s.gyro_rad_s = {0.0, 0.0, 0.1};
    s.accel_m_s2 = {0.0, 0.0, -9.81};
    s.counter = static_cast<std::uint32_t>(i);
    s.source_id = ctx.source_id();
    return s;
  }
  void corrupt(insd::ImuSample& s) const {
    if (fault_ == "nan") s.gyro_rad_s[0] = std::numeric_limits<double>::quiet_NaN();
    if (fault_ == "inf") s.accel_m_s2[2] = std::numeric_limits<double>::infinity();
    if (fault_ == "absurd") s.gyro_rad_s = {1e6, 0.0, 0.0};
    if (fault_ == "backwards") s.t_ns -= 1'000'000'000;
    if (fault_ == "far_ahead") s.t_ns += 1'000'000'000'000;
  }
  bool push(insd::SourceContext& ctx, const insd::ImuSample& s) const {
    if (!fast_) {
      // Paced on the sample's own time; a sample stamped in the past or future is sent now.
      const std::int64_t due = std::min(s.t_ns, ctx.now_ns() + 1'000'000'000);
      const timespec ts{static_cast<time_t>(due / 1'000'000'000), static_cast<long>(due % 1'000'000'000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    }
    // Lockstep: false only when the service stops. Real time: false is a counted drop.
    return ctx.push(insd::SensorRecord::of(s)) || !ctx.lockstep();
  }

  std::string fault_ = "none";
  double rate_hz_ = 200;
  std::int64_t samples_ = 2000, fault_at_ = 0, fault_samples_ = 1, stall_ns_ = 0;
  bool fast_ = true;
};

}  // namespace

INSD_REGISTER_PLUGIN(kSource, FaultSource, "fault_source", "1.0", "reliability test source that misbehaves", kOptions)
