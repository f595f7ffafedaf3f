// A short motion from rest to rest, measured by the IMU alone between its two zero velocities.
//
// Between two rests the local position integrates the filter's velocity, which follows the GNSS
// velocity's noise (an LS20031's 0.1 m/s at 5 Hz is +-0.1 m over a 5 s drive, integrated). The
// strapdown alone does better over seconds: its velocity error is the tilt's random walk (the gyro's
// angle random walk) times g, integrated, and the second rest measures where it ended: the free-
// inertial velocity there should be zero. For a random-walk tilt the velocity error grows as an
// integrated random walk, and given its end value e_v after a motion of T seconds the expected
// displacement error is (3/8) T e_v (Cov(D, v_T) / Var(v_T) = (T^4/8) / (T^3/3)), leaving a sixteenth
// of the variance, g^2 sigma^2 T^5 / 320 (sigma: the angle random walk, rad/sqrt(s)).
//
// So the bridge runs its own strapdown, free of every correction (the filter's tilt follows the
// GNSS velocity's noise too): from the filter's attitude and biases where the motion begins, it
// integrates the raw gyro and accelerometer from kLookback_s before the rest let go (the rest test
// ends late, the motion had begun), through the motion and kSettle_s into the next rest (it begins
// early, on a stop's quiet tail), removes (3/8) T e_v, and hands the local position the difference to what it
// integrated, weighted by the two variances: the local position's own growth over the motion
// against the bridge's. A long motion makes the bridge's T^5 dominate: its weight goes to zero, and
// beyond kMaxMotion_s it is not even kept; nor is a motion that turns or tilts (kMaxRotation_rad).
//
// Fixed-size state (a ring of the last increments at rest): no allocation, the estimator thread.
#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace insd::ins {

class RestBridge {
 public:
  static constexpr double kLookback_s = 1.0;   // beyond the rest's latency at a smooth start
  static constexpr double kSettle_s = 0.5;     // a smooth stop's quiet tail
  static constexpr double kMaxMotion_s = 60.0; // the bridge's weight is nil long before
  // A turn or a tilt between the rests brings the gyro's scale error and the accelerometer's
  // into the strapdown (0.5 % of g through a 60 deg pitch is 0.05 m/s^2), which its T^5 variance
  // does not hold: only a motion that stays within this of its start attitude is bridged.
  static constexpr double kMaxRotation_rad = 0.0873;  // 5 deg
  static constexpr std::size_t kRing = 256;    // the lookback and the rest before it that levels

  explicit RestBridge(double angle_random_walk_rad_sqrt_s = 0.0) : arw_rad_sqrt_s_(angle_random_walk_rad_sqrt_s) {}

  struct Step {
    double dt_s = 0.0;
    Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();   // raw, body FRD
    Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();   // raw specific force, body FRD
    Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // the filter's attitude, body -> NED
    Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
    double gravity_down_m_s2 = 9.80665;
    bool at_rest = false;  // the local position's rest (the estimator's, held)
    Eigen::Vector3d local_ned_m = Eigen::Vector3d::Zero();          // where the local position is
    Eigen::Vector3d local_var_m2 = Eigen::Vector3d::Zero();         // and its variance
  };
  // One IMU step. Returns true with `correction_ned_m` (horizontal only, NED) when a motion from
  // rest to rest has just been bridged.
  bool step(const Step& s, Eigen::Vector3d& correction_ned_m);

 private:
  enum class Phase { kIdle, kRest, kMoving, kSettling };
  void start_motion(const Step& s);
  void integrate(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s);
  double arw_rad_sqrt_s_;
  Phase phase_ = Phase::kIdle;
  // At rest: the last increments and their steps, to start the motion kLookback_s back.
  std::array<Eigen::Vector3d, kRing> ring_gyro_{}, ring_accel_{};
  std::array<double, kRing> ring_dt_{};
  std::size_t ring_n_ = 0, ring_next_ = 0;
  // In motion: the free-inertial velocity and displacement, and what the local position did.
  Eigen::Quaterniond q_free_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_start_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_rad_s_ = Eigen::Vector3d::Zero(), accel_bias_m_s2_ = Eigen::Vector3d::Zero();
  double gravity_down_m_s2_ = 9.80665;
  Eigen::Vector3d rest_accel_ned_m_s2_ = Eigen::Vector3d::Zero();  // the strapdown's reading at rest
  Eigen::Vector3d v_free_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_free_ = Eigen::Vector3d::Zero();
  double t_s_ = 0.0, settle_s_ = 0.0;
  Eigen::Vector3d local_start_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sd_start_m_ = Eigen::Vector3d::Zero();
};

}  // namespace insd::ins
