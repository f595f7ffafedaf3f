// Publication slots at a fixed rate on the estimate's own clock (px4_dds, ardupilot_dds): an
// estimate goes out when it is at or past the next slot (less a quarter period, so the jitter of
// the newest IMU sample's time does not push a slot to the next estimate); slots advance by exactly
// one period, so the mean rate is the configured one for any estimator rate above it. After a gap
// (estimator stalled, a replay paused) the grid restarts at the next estimate instead of bursting.
#pragma once

#include <cstdint>

namespace insd::dds {

class RateGate {
 public:
  void set_rate(double rate_hz) { period_ns_ = static_cast<std::int64_t>(1e9 / rate_hz); }
  bool admit(std::int64_t t_ns) {
    if (started_ && t_ns < next_ns_ - period_ns_ / 4) return false;
    const bool resync = !started_ || t_ns >= next_ns_ + period_ns_;
    next_ns_ = resync ? t_ns + period_ns_ : next_ns_ + period_ns_;
    started_ = true;
    return true;
  }

 private:
  std::int64_t period_ns_ = 20'000'000;
  std::int64_t next_ns_ = 0;
  bool started_ = false;
};

}  // namespace insd::dds
