// The local position (ROS's `odom` beside the GNSS-tied `map`): NED axes from the point where the
// INS first knew its velocity, continuous by construction. It integrates the INS's corrected
// velocity, stands still at rest (where the zero-velocity updates hold the velocity at zero), and
// in motion is pulled towards the absolute position with a time constant of minutes, weighted per
// axis by how far its own drift can have grown against the absolute position's error (its
// variance over both), so that it cannot drift away forever while a GNSS correction, a reset of
// the absolute position or a failover moves it only through that slow pull, never by a step, and
// a short drive from a rest is the INS's alone.
//
// A short motion from rest to rest is also measured by the IMU alone between its two zero
// velocities (rest_bridge.hpp), and that measurement, weighted against the integrated velocity's
// own variance, is taken in just after the stop (over kCatchUp_s): the filter's velocity follows
// the GNSS velocity's noise, which over a few seconds the strapdown does not.
//
// Its variance is relative to the start point: it grows with the velocity's (the velocity error
// integrated as if fully correlated over the step, the conservative bound) and is pulled towards
// the absolute position's with the same time constant. Plain values, no allocation: it runs on
// the estimator thread. It is not filter state: it survives the filter's resets.
//
// "At rest" is the estimator's rest, or a quiet IMU with a velocity below kStillSpeed_m_s: the
// estimator leaves its rest for a fix interval whenever one noisy GNSS speed exceeds its gate,
// and without the zero-velocity updates the velocity then carries the receiver's corrections
// (centimetres per second, mostly vertical), which are not motion. A vehicle moving as quietly
// (steady speed, no vibration) has a velocity well above it.
#pragma once

#include <Eigen/Core>

#include "insd/ins/rest_bridge.hpp"

namespace insd::ins {

inline constexpr double kStillSpeed_m_s = 0.05;

class LocalPosition {
 public:
  struct Step {
    double dt_s = 0.0;
    bool velocity_known = false;
    Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel_var_m2_s2 = Eigen::Vector3d::Zero();
    bool at_rest = false;    // the estimator's verdict (zero-velocity updates applied)
    bool imu_quiet = false;  // the IMU's own rest detector, before the estimator's speed gates
    bool absolute_known = false;  // the absolute position below is valid
    Eigen::Vector3d abs_ned_m = Eigen::Vector3d::Zero();  // from the navigation origin
    Eigen::Vector3d abs_var_m2 = Eigen::Vector3d::Zero();
    // What the rest-to-rest bridge's own strapdown needs (rest_bridge.hpp).
    Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
    Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
    double gravity_down_m_s2 = 9.80665;
  };

  // angle_random_walk_rad_sqrt_s: the gyro's, for the rest-to-rest bridge (rest_bridge.hpp; 0 = off).
  explicit LocalPosition(double pull_time_s = 300.0, double angle_random_walk_rad_sqrt_s = 0.0)
      : pull_time_s_(pull_time_s), bridge_(angle_random_walk_rad_sqrt_s) {}
  void set_pull_time(double pull_time_s) { pull_time_s_ = pull_time_s; }

  void step(const Step& s);

  bool started() const { return started_; }
  const Eigen::Vector3d& ned_m() const { return ned_m_; }
  const Eigen::Vector3d& var_m2() const { return var_m2_; }

 private:
  double pull_time_s_;
  bool started_ = false;
  static constexpr double kSlowStart_s = 1.0;  // what a slow start may have moved is kept this long
  static constexpr double kCatchUp_s = 0.25;   // and taken in over this, once the motion shows
  bool rest_held_ = false;  // an estimator's rest, held until the velocity shows motion
  Eigen::Vector3d slow_start_m_ = Eigen::Vector3d::Zero();  // moved while too slow to tell
  double slow_s_ = 0.0;                                       // for this long
  Eigen::Vector3d catch_up_m_ = Eigen::Vector3d::Zero();    // of it, not yet taken in
  RestBridge bridge_;
  Eigen::Vector3d bridged_m_ = Eigen::Vector3d::Zero();      // a bridge's correction, not yet taken in
  // The absolute position's offset from the local one when it first became known: the pull's
  // target is the absolute position minus it, so a local frame that started before the first fix
  // (at rest) is not dragged to the origin.
  bool anchored_ = false;
  Eigen::Vector3d anchor_ned_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ned_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d var_m2_ = Eigen::Vector3d::Zero();
};

}  // namespace insd::ins
