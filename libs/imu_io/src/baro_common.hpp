// Helpers shared by the barometer drivers (private to the library).
#pragma once

#include <chrono>
#include <cstdint>
#include <thread>

namespace insd::imu_io::detail {

// Pacing of a free-running chip's reads: due once per period, never in a burst after a late call.
class ReadPacer {
 public:
  void start(double rate_hz) {
    period_ns_ = static_cast<std::int64_t>(1e9 / rate_hz);
    next_ns_ = 0;
  }
  bool due(std::int64_t now_ns) const { return now_ns >= next_ns_; }
  void done(std::int64_t now_ns) {
    next_ns_ = next_ns_ == 0 || now_ns - next_ns_ > period_ns_ ? now_ns + period_ns_ : next_ns_ + period_ns_;
  }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  std::int64_t period_ns_ = 0;
  std::int64_t next_ns_ = 0;
};

// After a soft reset the chip copies its calibration from NVM before it answers (BMP280/BMP388:
// 2 ms start-up; MS5611: 2.8 ms PROM reload). configure() runs before sampling starts.
inline void wait_after_reset() { std::this_thread::sleep_for(std::chrono::milliseconds(3)); }

}  // namespace insd::imu_io::detail
