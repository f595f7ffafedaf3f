#include "insd/attitude/rest_detector.hpp"

#include <algorithm>

namespace insd::attitude {

bool RestDetector::update(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& gyro_bias_rad_s,
                          const Eigen::Vector3d& accel_m_s2, double dt_s) {
  if (!state_.primed) {
    state_.gyro_lp_rad_s = gyro_rad_s;
    state_.accel_lp_m_s2 = accel_m_s2;
    state_.primed = true;
  }
  const double k = std::clamp(dt_s / params_.lpf_tau_s, 0.0, 1.0);
  state_.gyro_lp_rad_s += k * (gyro_rad_s - state_.gyro_lp_rad_s);
  state_.accel_lp_m_s2 += k * (accel_m_s2 - state_.accel_lp_m_s2);
  const bool still = (state_.gyro_lp_rad_s - gyro_bias_rad_s).norm() < params_.gyro_max_rad_s &&
                     (accel_m_s2 - state_.accel_lp_m_s2).norm() < params_.accel_dev_max_m_s2 &&
                     (gyro_rad_s - gyro_bias_rad_s).norm() < 3.0 * params_.gyro_max_rad_s;
  state_.still_s = still ? state_.still_s + dt_s : 0.0;
  state_.at_rest = state_.still_s >= params_.min_duration_s;
  return state_.at_rest;
}

}  // namespace insd::attitude
