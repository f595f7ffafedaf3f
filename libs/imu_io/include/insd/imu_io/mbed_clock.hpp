// Maps the mbed's sample clock onto the board's CLOCK_MONOTONIC with an offset and drift estimate.
//
// Every IMU_TIME frame gives a pair (mbed sample time, host receive time). The receive time is the
// sample time plus a delay that is never negative (queueing on the mbed, bus arbitration, the
// driver), so the lower envelope of (receive - mbed) is the clock offset plus the smallest delay.
// The mapper keeps the minimum of that difference over blocks of one second of mbed time, fits a
// line through the last kBlocks minima (least squares: intercept = offset, slope = drift), and maps
// a sample time along it. The mapped time is never later than the frame's own receive time.
// The mbed's 32-bit microsecond counter is unwrapped here; a jump backwards (the mbed rebooted)
// starts the estimate again. So does a fit whose drift no oscillator has (beyond kMaxDrift): the
// pairs then do not come from one pair of clocks (the host clock stepped, a log was spliced), and
// the mapper starts again from the latest block rather than extrapolate along a nonsense line.
#pragma once

#include <array>
#include <cstdint>

namespace insd::imu_io {

class MbedClockMapper {
 public:
  static constexpr int kBlocks = 16;
  static constexpr std::int64_t kBlock_ns = 1'000'000'000;
  // 1 %: a crystal is within 100 ppm, a factory-trimmed RC oscillator within 1 % over temperature.
  static constexpr double kMaxDrift = 0.01;

  // Feeds one (mbed time, receive time) pair; returns the mapped host time of the sample.
  std::int64_t map(std::uint32_t mbed_time_us, std::int64_t rx_ns);
  // Mapping of an already-unwrapped mbed time without feeding the estimate.
  std::int64_t to_host_ns(std::int64_t mbed_ns) const;

  double drift_ppm() const { return drift_ * 1e6; }  // host seconds per mbed second, minus 1
  std::int64_t offset_ns() const { return static_cast<std::int64_t>(intercept_ns_); }
  std::uint64_t resets() const { return resets_; }  // mbed restarts and implausible fits
  bool fitted() const { return n_blocks_ >= 2; }
  void reset();

 private:
  struct Block {
    std::int64_t mbed_ns;
    std::int64_t min_delta_ns;
  };
  void close_block();
  void refit();

  bool started_ = false;
  std::uint32_t last_raw_us_ = 0;
  std::int64_t mbed_ns_ = 0;  // unwrapped
  std::int64_t block_start_ns_ = 0;
  Block current_{0, 0};
  bool current_valid_ = false;
  std::array<Block, kBlocks> blocks_{};
  int n_blocks_ = 0, next_block_ = 0;
  double intercept_ns_ = 0.0;  // offset at mbed time ref_ns_
  double ref_ns_ = 0.0;
  double drift_ = 0.0;
  std::uint64_t resets_ = 0;
};

}  // namespace insd::imu_io
