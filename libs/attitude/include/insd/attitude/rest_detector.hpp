// Rest detection shared by the attitude filters: the body is at rest when the low-passed gyro
// rate is small and the accelerometer stays close to its own low-passed value, both for at least
// `min_duration_s`. At rest the gyro reads only its bias, so the filters learn it quickly.
#pragma once

#include <Eigen/Core>

namespace insd::attitude {

struct RestParams {
  double gyro_max_rad_s = 0.035;     // ~2 deg/s: well above a MEMS gyro's residual bias
  double accel_dev_max_m_s2 = 0.5;   // deviation of the accelerometer from its low-passed value
  double min_duration_s = 1.5;       // rest must last this long before it counts
  double lpf_tau_s = 0.5;            // smoothing of the gyro and accelerometer seen by the test
};

struct RestState {
  Eigen::Vector3d gyro_lp_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_lp_m_s2 = Eigen::Vector3d::Zero();
  double still_s = 0.0;  // how long the test has held
  bool primed = false;   // the low-pass filters have seen a sample
  bool at_rest = false;
};

class RestDetector {
 public:
  explicit RestDetector(const RestParams& params = {}) : params_(params) {}
  // gyro_rad_s is the raw (not bias-corrected) rate: the test compares it with the bias estimate.
  bool update(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& gyro_bias_rad_s,
              const Eigen::Vector3d& accel_m_s2, double dt_s);
  bool at_rest() const { return state_.at_rest; }
  const Eigen::Vector3d& gyro_lp_rad_s() const { return state_.gyro_lp_rad_s; }
  const RestState& state() const { return state_; }
  void restore(const RestState& s) { state_ = s; }
  void reset() { state_ = RestState{}; }
  const RestParams& params() const { return params_; }

 private:
  RestParams params_;
  RestState state_;
};

}  // namespace insd::attitude
