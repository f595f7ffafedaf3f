// The attitude cores' rest test: the body is at rest when the low-passed gyro rate, less the bias,
// is small and the accelerometer stays close to its own low-passed value, both for at least
// `min_duration_s`. At rest the gyro reads only its bias, so the filters learn it quickly. The
// test is the one rest detector's (insd/navmath/rest_detector.hpp), configured by rest_config().
#pragma once

#include "insd/navmath/rest_detector.hpp"

namespace insd::attitude {

struct RestParams {
  double gyro_max_rad_s = 0.035;     // ~2 deg/s: well above a MEMS gyro's residual bias
  double accel_dev_max_m_s2 = 0.5;   // deviation of the accelerometer from its low-passed value
  double min_duration_s = 1.5;       // rest must last this long before it counts
  double lpf_tau_s = 0.5;            // smoothing of the gyro and accelerometer seen by the test
};

using RestState = navmath::RestDetector::State;

// The mean rate below gyro_max_rad_s and each sample's rate below three times it (a quick turn
// within the low-pass is no rest either); no bound on the gyro's own deviation.
inline navmath::RestConfig rest_config(const RestParams& p) {
  return {.statistic = navmath::RestStatistic::kDeviation,
          .window_s = p.lpf_tau_s,
          .accel_max_m_s2 = p.accel_dev_max_m_s2,
          .mean_rate_max_rad_s = p.gyro_max_rad_s,
          .peak_rate_max_rad_s = 3.0 * p.gyro_max_rad_s,
          .hold_s = p.min_duration_s};
}

}  // namespace insd::attitude
