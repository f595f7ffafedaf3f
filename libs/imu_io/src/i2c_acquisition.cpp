#include "insd/imu_io/i2c_acquisition.hpp"

#include <time.h>

#include <spdlog/spdlog.h>

#include "insd/time.hpp"

namespace insd::imu_io {
namespace {

void log_stats(const I2cImuSampler& sampler, const I2cSourceConfig& config) {
  const I2cSourceStats& s = sampler.stats();
  spdlog::info("imu_i2c {}: {} samples ({} mag, {} baro), {} missed ({} not ready, {} overruns), drift {:.0f} ppm, "
               "{} retries, {} failed transfers, {} stale, {} recovered, {} saturated",
               config.bus, s.imu_samples, s.mag_samples, s.baro_samples, s.missed, s.not_ready, s.overruns, s.drift_ppm,
               s.retries, s.failures, s.stale_events, s.recoveries, s.saturated);
}

}  // namespace

Status run_i2c_acquisition(SourceContext& ctx, I2cImuSampler& sampler, const I2cSourceConfig& config) {
  const auto period_ns = static_cast<std::int64_t>(1e9 / config.timing.rate_hz);
  const auto stats_every_ns = static_cast<std::int64_t>(config.stats_interval_s * 1e9);
  std::int64_t next_ns = monotonic_now_ns() + period_ns;
  std::int64_t next_stats_ns = monotonic_now_ns() + stats_every_ns;
  while (!ctx.stop_requested()) {
    sleep_until_monotonic_ns(next_ns);
    // Wait for data-ready up to half a period: a chip whose clock runs slow still lands in its tick.
    I2cImuSampler::Output out = sampler.tick(next_ns + period_ns / 2);
    if (out.has_imu) {
      out.imu.source_id = ctx.source_id();
      ctx.push(SensorRecord::of(out.imu));
    }
    if (out.has_mag) {
      out.mag.source_id = ctx.source_id();
      ctx.push(SensorRecord::of(out.mag));
    }
    if (out.has_baro) {
      out.baro.source_id = ctx.source_id();
      ctx.push(SensorRecord::of(out.baro));
    }
    next_ns += period_ns;
    const std::int64_t now_ns = monotonic_now_ns();
    if (now_ns > next_ns) {
      const std::int64_t late_periods = (now_ns - next_ns) / period_ns + 1;
      sampler.skip(static_cast<std::uint64_t>(late_periods));
      next_ns += late_periods * period_ns;
    }
    if (stats_every_ns > 0 && now_ns >= next_stats_ns) {
      log_stats(sampler, config);
      next_stats_ns = now_ns + stats_every_ns;
    }
  }
  log_stats(sampler, config);
  return Status::ok();
}

}  // namespace insd::imu_io
