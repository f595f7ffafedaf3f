#include "insd/imu_io/mbed_clock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace insd::imu_io {

void MbedClockMapper::reset() {
  const std::uint64_t resets = resets_ + (started_ ? 1 : 0);
  *this = MbedClockMapper{};
  resets_ = resets;
}

std::int64_t MbedClockMapper::map(std::uint32_t mbed_time_us, std::int64_t rx_ns) {
  if (started_) {
    const auto step_us = static_cast<std::int32_t>(mbed_time_us - last_raw_us_);  // wraps cleanly
    if (step_us < 0) reset();  // went backwards: the mbed restarted its clock
  }
  if (!started_) {
    started_ = true;
    mbed_ns_ = static_cast<std::int64_t>(mbed_time_us) * 1000;
    block_start_ns_ = mbed_ns_;
  } else {
    mbed_ns_ += static_cast<std::int64_t>(static_cast<std::uint32_t>(mbed_time_us - last_raw_us_)) * 1000;
  }
  last_raw_us_ = mbed_time_us;

  if (mbed_ns_ - block_start_ns_ >= kBlock_ns) {
    close_block();
    block_start_ns_ = mbed_ns_;
  }
  const std::int64_t delta = rx_ns - mbed_ns_;
  if (!current_valid_ || delta < current_.min_delta_ns) {
    current_ = {mbed_ns_, delta};
    current_valid_ = true;
  }
  if (!fitted()) {
    // Until two blocks exist, the running minimum is the best offset there is.
    const std::int64_t best = n_blocks_ == 1 ? std::min(blocks_[0].min_delta_ns, current_.min_delta_ns) : current_.min_delta_ns;
    intercept_ns_ = static_cast<double>(best);
    ref_ns_ = static_cast<double>(mbed_ns_);
    drift_ = 0.0;
  }
  return std::min(to_host_ns(mbed_ns_), rx_ns);
}

std::int64_t MbedClockMapper::to_host_ns(std::int64_t mbed_ns) const {
  // The offset in double, the sum in integers (a log's epoch times are 1.7e18 ns, where a double
  // steps by 256 ns), both saturated: the mapped time is an int64 whatever pairs were fed.
  constexpr double kLimit = 9.0e18;  // inside int64 after rounding to double
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  const double offset = std::clamp(intercept_ns_ + drift_ * (static_cast<double>(mbed_ns) - ref_ns_), -kLimit, kLimit);
  std::int64_t host_ns = 0;
  if (__builtin_add_overflow(mbed_ns, static_cast<std::int64_t>(offset), &host_ns)) return offset > 0.0 ? kMax : -kMax;
  return host_ns;
}

void MbedClockMapper::close_block() {
  if (!current_valid_) return;
  blocks_[static_cast<std::size_t>(next_block_)] = current_;
  next_block_ = (next_block_ + 1) % kBlocks;
  n_blocks_ = std::min(n_blocks_ + 1, kBlocks);
  current_valid_ = false;
  if (fitted()) refit();
}

void MbedClockMapper::refit() {
  // Least squares on (mbed time, min delta), centred for precision.
  double mean_t = 0.0, mean_d = 0.0;
  for (int i = 0; i < n_blocks_; ++i) {
    mean_t += static_cast<double>(blocks_[static_cast<std::size_t>(i)].mbed_ns);
    mean_d += static_cast<double>(blocks_[static_cast<std::size_t>(i)].min_delta_ns);
  }
  mean_t /= n_blocks_;
  mean_d /= n_blocks_;
  double stt = 0.0, std_ = 0.0;
  for (int i = 0; i < n_blocks_; ++i) {
    const double dt = static_cast<double>(blocks_[static_cast<std::size_t>(i)].mbed_ns) - mean_t;
    const double dd = static_cast<double>(blocks_[static_cast<std::size_t>(i)].min_delta_ns) - mean_d;
    stt += dt * dt;
    std_ += dt * dd;
  }
  const double drift = stt > 0.0 ? std_ / stt : 0.0;
  if (!(std::abs(drift) <= kMaxDrift)) {
    // No oscillator drifts like that: the minima are not of one clock pair. Keep the newest
    // block alone; map() then falls back to its running minimum until a new fit forms.
    blocks_[0] = blocks_[static_cast<std::size_t>((next_block_ + kBlocks - 1) % kBlocks)];
    n_blocks_ = 1;
    next_block_ = 1;
    ++resets_;
    return;
  }
  drift_ = drift;
  ref_ns_ = mean_t;
  intercept_ns_ = mean_d;
}

}  // namespace insd::imu_io
