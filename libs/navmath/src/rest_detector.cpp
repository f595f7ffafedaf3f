#include "insd/navmath/rest_detector.hpp"

#include <algorithm>
#include <cmath>

namespace insd::navmath {

bool RestDetector::update(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2,
                          double dt_s, const Eigen::Vector3d& gyro_bias_rad_s) {
  State& s = state_;
  if (config_.statistic == RestStatistic::kBlockSpread) {
    if (gyro_rad_s.allFinite() && accel_m_s2.allFinite()) {
      ++s.block_n;
      welford_add(s.block_n, s.gyro_mean_rad_s, s.gyro_m2, gyro_rad_s);
      welford_add(s.block_n, s.accel_mean_m_s2, s.accel_m2, accel_m_s2);
    }
    return s.at_rest;
  }
  if (!s.primed) {
    s.gyro_mean_rad_s = gyro_rad_s;
    s.accel_mean_m_s2 = accel_m_s2;
    s.primed = true;
    if (config_.first_sample_primes_only) return s.at_rest;
  }
  const double k = std::clamp(dt_s / config_.window_s, 0.0, 1.0);
  const Eigen::Vector3d dg = gyro_rad_s - s.gyro_mean_rad_s, da = accel_m_s2 - s.accel_mean_m_s2;
  s.gyro_mean_rad_s += k * dg;
  s.accel_mean_m_s2 += k * da;
  if (config_.statistic == RestStatistic::kSpread) {
    s.gyro_m2 = (1.0 - k) * (s.gyro_m2 + k * dg.cwiseAbs2());
    s.accel_m2 = (1.0 - k) * (s.accel_m2 + k * da.cwiseAbs2());
  }
  return hold(quiet(gyro_rad_s, accel_m_s2, gyro_bias_rad_s), dt_s);
}

bool RestDetector::close_block(double duration_s) {
  State& s = state_;
  const bool q = s.block_n >= 3 &&
                 spread_below(welford_std(s.block_n, s.gyro_m2), welford_std(s.block_n, s.accel_m2), config_);
  const bool rest = hold(q, duration_s);
  s.block_n = 0;
  s.gyro_mean_rad_s.setZero();
  s.accel_mean_m_s2.setZero();
  s.gyro_m2.setZero();
  s.accel_m2.setZero();
  return rest;
}

bool RestDetector::quiet(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2,
                         const Eigen::Vector3d& gyro_bias_rad_s) const {
  const State& s = state_;
  bool q = false;
  if (config_.statistic == RestStatistic::kDeviation) {
    q = (gyro_rad_s - s.gyro_mean_rad_s).norm() < config_.gyro_max_rad_s &&
        (accel_m_s2 - s.accel_mean_m_s2).norm() < config_.accel_max_m_s2;
  } else {
    q = std::sqrt(s.gyro_m2.sum() / 3.0) < config_.gyro_max_rad_s &&
        std::sqrt(s.accel_m2.sum() / 3.0) < config_.accel_max_m_s2;
  }
  return q && mean_rate_rad_s(gyro_bias_rad_s) < config_.mean_rate_max_rad_s &&
         (gyro_rad_s - gyro_bias_rad_s).norm() < config_.peak_rate_max_rad_s;
}

bool RestDetector::hold(bool quiet, double dt_s) {
  State& s = state_;
  const auto no_rest = [&s](bool restart_hold) {
    if (restart_hold) s.quiet_s = 0.0;
    s.rest_s = 0.0;
    s.at_rest = false;
    return false;
  };
  if (!quiet) return no_rest(true);
  s.quiet_s += dt_s;
  if (s.quiet_s < config_.hold_s) return no_rest(false);
  // Quiet for the hold, so the means have settled; from here the mean specific force must stay
  // where it was when the rest began.
  if (!s.at_rest) s.accel_at_rest_start_m_s2 = s.accel_mean_m_s2;
  if ((s.accel_mean_m_s2 - s.accel_at_rest_start_m_s2).norm() > config_.accel_shift_max_m_s2) {
    return no_rest(true);
  }
  s.rest_s += dt_s;
  s.at_rest = true;
  return true;
}

}  // namespace insd::navmath
