// The one rest detector: is the IMU at rest? The attitude cores (bias learning), the INS (zero-
// velocity and zero-rate updates, stationary alignment), the seed position and the calibration's
// still periods all ask it, each with its own configuration (RestConfig):
//
//                                                  attitude     INS          calibration
//   statistic      what "quiet" measures (below)   kDeviation   kSpread      kBlockSpread
//   window_s       the exponential means' constant 0.5 s        0.5 s        blocks of 0.5 s
//   gyro/accel_max bound on the statistic          -, 0.5       0.02, 0.15   0.02, 0.15
//   mean_rate_max  |mean gyro - bias| in the test  2 deg/s      (a gate)     -
//   peak_rate_max  |gyro - bias| of each sample    6 deg/s      -            -
//   accel_shift    of the mean since rest began    -            0.05 m/s^2   -
//   hold_s         the test holds this long first  1.5 s        0.5 s        0
//
// Statistics:
//   kDeviation   |x - exponential mean of x|: this sample's distance from its low-passed value.
//   kSpread      exponentially weighted standard deviation, RMS over the three axes. At rest it is
//                sensor noise; an engine, a road or hands widen it.
//   kBlockSpread sample standard deviation per axis over a block of samples the caller closes
//                (close_block), largest axis, with at least 3 samples: a recording is cut into
//                blocks at its own timestamps, and a block forgets the motion before it at once.
//
// The mean-rate rule (a turn in place is as quiet as rest) is part of the held test when
// mean_rate_max_rad_s is finite (the attitude cores). The INS applies it after the hold with
// mean_rate_rad_s(), with the Earth's rate, because its IMU-quiet flag and rest duration serve
// users that must not wait a new hold after a turn.
//
// Real-time safe: fixed-size state, no allocation. The state is a value (snapshot, restore).
#pragma once

#include <cstddef>
#include <limits>

#include <Eigen/Core>

namespace insd::navmath {

enum class RestStatistic { kDeviation, kSpread, kBlockSpread };

struct RestConfig {
  static constexpr double kOff = std::numeric_limits<double>::infinity();
  RestStatistic statistic = RestStatistic::kSpread;
  double window_s = 0.5;               // time constant of the exponential means (and spread)
  double gyro_max_rad_s = kOff;        // bound on the gyro's statistic
  double accel_max_m_s2 = kOff;        // bound on the accelerometer's statistic
  double mean_rate_max_rad_s = kOff;   // bound on |exponential mean gyro - bias| in the test
  double peak_rate_max_rad_s = kOff;   // bound on |gyro - bias| of each sample in the test
  // A vehicle that starts to move smoothly stays quiet; its mean specific force shifts, though,
  // from the value it had when the rest began. A shift restarts the hold.
  double accel_shift_max_m_s2 = kOff;
  double hold_s = 0.0;                 // how long the test must hold before rest is declared
  bool first_sample_primes_only = false;  // the first sample sets the means and is not tested
};

// Welford's update of a running mean and sum of squared deviations per axis, n counting x: a
// large offset (an uncalibrated gyro's bias) costs no precision.
inline void welford_add(std::size_t n, Eigen::Vector3d& mean, Eigen::Vector3d& m2,
                        const Eigen::Vector3d& x) {
  const double k = static_cast<double>(n);
  const Eigen::Vector3d d = x - mean;
  mean += d / k;
  m2 += d.cwiseProduct(x - mean);
}

// Sample standard deviation per axis from Welford's sums (zero below two samples).
inline Eigen::Vector3d welford_std(std::size_t n, const Eigen::Vector3d& m2) {
  if (n < 2) return Eigen::Vector3d::Zero();
  return (m2 / static_cast<double>(n - 1)).cwiseSqrt();
}

// The block test on per-axis standard deviations: every axis below its bound.
inline bool spread_below(const Eigen::Vector3d& gyro_std_rad_s, const Eigen::Vector3d& accel_std_m_s2,
                         const RestConfig& c) {
  return gyro_std_rad_s.maxCoeff() < c.gyro_max_rad_s && accel_std_m_s2.maxCoeff() < c.accel_max_m_s2;
}

class RestDetector {
 public:
  struct State {
    Eigen::Vector3d gyro_mean_rad_s = Eigen::Vector3d::Zero();  // exponential, or the block's
    Eigen::Vector3d accel_mean_m_s2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_m2 = Eigen::Vector3d::Zero();   // kSpread: variance; kBlockSpread: Welford sum
    Eigen::Vector3d accel_m2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_at_rest_start_m_s2 = Eigen::Vector3d::Zero();
    double quiet_s = 0.0;  // how long the test has held
    double rest_s = 0.0;   // how long rest has lasted
    std::size_t block_n = 0;
    bool primed = false;
    bool at_rest = false;
  };

  RestDetector() = default;
  explicit RestDetector(const RestConfig& config) : config_(config) {}
  void configure(const RestConfig& config) {
    config_ = config;
    reset();
  }
  void reset() { state_ = State{}; }

  // One IMU sample (FRD body rates and specific force) after dt_s > 0. gyro_bias_rad_s is what
  // the mean- and peak-rate rules subtract. Returns at_rest(). kBlockSpread only accumulates
  // (finite samples) until close_block().
  bool update(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s,
              const Eigen::Vector3d& gyro_bias_rad_s = Eigen::Vector3d::Zero());
  // kBlockSpread: tests the block accumulated since the last close, which lasted duration_s.
  bool close_block(double duration_s);

  bool at_rest() const { return state_.at_rest; }
  double rest_duration_s() const { return state_.rest_s; }
  const Eigen::Vector3d& gyro_mean_rad_s() const { return state_.gyro_mean_rad_s; }
  const Eigen::Vector3d& accel_mean_m_s2() const { return state_.accel_mean_m_s2; }
  // |mean gyro - bias - Earth's rate in the body frame|: what a rest leaves of a turn.
  double mean_rate_rad_s(const Eigen::Vector3d& gyro_bias_rad_s,
                         const Eigen::Vector3d& earth_rate_b_rad_s = Eigen::Vector3d::Zero()) const {
    return (state_.gyro_mean_rad_s - gyro_bias_rad_s - earth_rate_b_rad_s).norm();
  }

  const State& state() const { return state_; }
  void restore(const State& s) { state_ = s; }
  const RestConfig& config() const { return config_; }

 private:
  bool quiet(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2,
             const Eigen::Vector3d& gyro_bias_rad_s) const;
  // Counts the test's hold, then the rest, and checks the mean specific force's shift.
  bool hold(bool quiet, double dt_s);

  RestConfig config_{};
  State state_{};
};

}  // namespace insd::navmath
