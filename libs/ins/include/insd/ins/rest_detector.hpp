// Rest detection from the IMU alone: exponentially weighted mean and variance of gyro and
// accelerometer over a window of a fraction of a second. At rest the spread is sensor noise;
// any motion of a real vehicle (engine, road, hands) widens it. A smooth simulated drive at
// constant speed is as quiet as rest, so the estimator also requires a small speed.
#pragma once

#include <Eigen/Core>

namespace insd::ins {

class RestDetector {
 public:
  struct Thresholds {
    double window_s = 0.5;
    double gyro_std_rad_s = 0.02;    // RMS over axes of the gyro's spread
    double accel_std_m_s2 = 0.15;    // RMS over axes of the accelerometer's spread
    // A vehicle that starts to move smoothly (a simulation, a gentle start) stays quiet; its mean
    // specific force shifts, though, from the value it had when the rest began.
    double accel_shift_m_s2 = 0.05;
  };

  void configure(const Thresholds& t) { thr_ = t; reset(); }
  void reset();
  // Returns whether the IMU looks at rest after this sample.
  bool update(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s);

  bool at_rest() const { return at_rest_; }
  double rest_duration_s() const { return rest_s_; }
  const Eigen::Vector3d& gyro_mean_rad_s() const { return gyro_mean_; }
  const Eigen::Vector3d& accel_mean_m_s2() const { return accel_mean_; }

 private:
  Thresholds thr_{};
  Eigen::Vector3d gyro_mean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_var_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_var_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_at_rest_start_ = Eigen::Vector3d::Zero();
  double quiet_s_ = 0.0;
  double rest_s_ = 0.0;
  bool at_rest_ = false;
  bool started_ = false;
};

}  // namespace insd::ins
