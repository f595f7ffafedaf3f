#include "insd/ins/rest_detector.hpp"

#include <algorithm>
#include <cmath>

namespace insd::ins {

void RestDetector::reset() {
  gyro_mean_.setZero();
  accel_mean_.setZero();
  gyro_var_.setZero();
  accel_var_.setZero();
  quiet_s_ = 0.0;
  rest_s_ = 0.0;
  at_rest_ = false;
  started_ = false;
}

bool RestDetector::update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt) {
  if (!started_) {
    gyro_mean_ = gyro;
    accel_mean_ = accel;
    started_ = true;
    return false;
  }
  const double alpha = std::clamp(dt / thr_.window_s, 0.0, 1.0);
  const Eigen::Vector3d dg = gyro - gyro_mean_, da = accel - accel_mean_;
  gyro_mean_ += alpha * dg;
  accel_mean_ += alpha * da;
  gyro_var_ = (1.0 - alpha) * (gyro_var_ + alpha * dg.cwiseAbs2());
  accel_var_ = (1.0 - alpha) * (accel_var_ + alpha * da.cwiseAbs2());
  const bool low_spread = std::sqrt(gyro_var_.sum() / 3.0) < thr_.gyro_std_rad_s &&
                          std::sqrt(accel_var_.sum() / 3.0) < thr_.accel_std_m_s2;
  // Quiet for a whole window first, so the means have settled; then the mean specific force must
  // stay where it was when the rest began. A shift restarts the wait.
  quiet_s_ = low_spread ? quiet_s_ + dt : 0.0;
  if (quiet_s_ < thr_.window_s) {
    rest_s_ = 0.0;
  } else {
    if (rest_s_ == 0.0) accel_at_rest_start_ = accel_mean_;
    if ((accel_mean_ - accel_at_rest_start_).norm() > thr_.accel_shift_m_s2) {
      quiet_s_ = 0.0;
      rest_s_ = 0.0;
    } else {
      rest_s_ += dt;
    }
  }
  at_rest_ = rest_s_ > 0.0;
  return at_rest_;
}

}  // namespace insd::ins
