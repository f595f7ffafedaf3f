// The INS's rest test from the IMU alone: exponentially weighted mean and spread of gyro and
// accelerometer over a window of a fraction of a second. At rest the spread is sensor noise; any
// motion of a real vehicle (engine, road, hands) widens it. Quiet for a whole window first, so the
// means have settled; then the mean specific force must stay where it was when the rest began (a
// smooth start is as quiet as rest). The one rest detector (insd/navmath/rest_detector.hpp) does it.
// A smooth simulated drive at constant speed is as quiet as rest too, so the estimator also
// requires a small speed, and a small mean rate (a turn in place): ins_filter.cpp.
#pragma once

#include "insd/navmath/rest_detector.hpp"

namespace insd::ins {

inline navmath::RestConfig ins_rest_config(double window_s, double gyro_std_rad_s,
                                           double accel_std_m_s2, double accel_shift_m_s2 = 0.05) {
  return {.statistic = navmath::RestStatistic::kSpread,
          .window_s = window_s,
          .gyro_max_rad_s = gyro_std_rad_s,
          .accel_max_m_s2 = accel_std_m_s2,
          .accel_shift_max_m_s2 = accel_shift_m_s2,
          .hold_s = window_s,
          .first_sample_primes_only = true};
}

}  // namespace insd::ins
