// The imu_i2c source thread's loop: wake on an absolute CLOCK_MONOTONIC schedule at rate_hz,
// run one sampler tick, push the records. Never bursts to catch up: periods lost to a late wake-up
// are counted as missed samples and skipped. Rate, drift and fault counters are logged every
// stats_interval_s (this is the source's thread, not the estimator's, so logging is allowed).
#pragma once

#include "insd/imu_io/i2c_config.hpp"
#include "insd/imu_io/i2c_sampler.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {

Status run_i2c_acquisition(SourceContext& ctx, I2cImuSampler& sampler, const I2cSourceConfig& config);

}  // namespace insd::imu_io
