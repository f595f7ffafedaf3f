// Gravity through vibration: a vehicle that stands with its motors running (a multirotor armed on
// the pad) or creeps along (a slow robot) never shows the rest detector its quiet, yet its mean
// specific force over a second is still gravity's reaction, to a fraction of a degree. The spread
// is vibration, not motion, when the body does not turn (the gyro's block mean is small) and the
// mean is steady (two consecutive blocks agree, and their norm is gravity's).
//
// The averager keeps block sums of the specific force, the rate and the field; the last two
// blocks that passed give the gravity estimate (their mean) and its honest tilt sigma.
// A value type: nothing allocates, a reset is `= {}`.
#pragma once

#include <Eigen/Core>

namespace insd::ins {

class GravityAverager {
 public:
  struct Thresholds {
    double window_s = 1.0;             // one block
    double max_rate_rad_s = 0.087;     // |block mean rate - gyro bias|: the body does not turn
    double max_shift_m_s2 = 0.1;       // block-to-block change of the mean beyond its own noise
    double max_norm_error_m_s2 = 0.3;  // | |mean| - g |: not accelerating
  };
  void configure(const Thresholds& t, double gravity_m_s2) {
    *this = GravityAverager{};
    thr_ = t;
    g_m_s2_ = gravity_m_s2;
  }

  // One IMU sample (FRD body); gyro_bias_rad_s is the current estimate (zero when cold).
  void add_imu(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s,
               const Eigen::Vector3d& gyro_bias_rad_s);
  // One magnetometer sample (FRD body), averaged over the same blocks.
  void add_mag(const Eigen::Vector3d& mag_b);

  // The last two blocks passed: gravity_mean_b() is a usable gravity estimate.
  bool steady() const { return steady_; }
  const Eigen::Vector3d& specific_force_mean_b() const { return f_mean_; }
  // The mean field of the same blocks (valid when mag_seen()).
  bool mag_seen() const { return mag_seen_; }
  const Eigen::Vector3d& mag_mean_b() const { return m_mean_; }
  // 1-sigma of the leveling from this estimate (rad): the blocks' disagreement and the mean's
  // noise, over g.
  double tilt_sigma_rad() const { return tilt_sigma_rad_; }
  // The body's mean rate over the blocks (bias removed), rad/s: what the heading turned by.
  double rate_rad_s() const { return rate_rad_s_; }
  // The accelerometer's white-noise density as the vibration makes it (the worst axis's
  // per-sample spread times sqrt(dt)): the velocity random walk the prediction must allow.
  double noise_density_m_s2_sqrt_hz() const { return noise_density_; }
  // The gyro's mean over the same blocks (the bias given to add_imu removed) and that mean's
  // 1-sigma from the samples' spread: the bias, where the vehicle stands.
  const Eigen::Vector3d& gyro_mean_rad_s() const { return w_mean_; }
  double gyro_mean_sd_rad_s() const { return w_mean_sd_; }

 private:
  struct Block {
    Eigen::Vector3d f_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d f_sq_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d w_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d w_sq_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d m_sum = Eigen::Vector3d::Zero();
    int n = 0, n_mag = 0;
    double t_s = 0.0;
  };
  void close_block();

  Thresholds thr_{};
  double g_m_s2_ = 9.80665;
  Block now_{};
  Block last_{};
  bool have_last_ = false;  // last_ passed the rate and norm tests
  bool steady_ = false;
  bool mag_seen_ = false;
  Eigen::Vector3d f_mean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_mean_ = Eigen::Vector3d::Zero();
  double tilt_sigma_rad_ = 0.0;
  double rate_rad_s_ = 0.0;
  double noise_density_ = 0.0;
  Eigen::Vector3d w_mean_ = Eigen::Vector3d::Zero();
  double w_mean_sd_ = 0.0;
};

}  // namespace insd::ins
