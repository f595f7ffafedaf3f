#include "insd/calibration/gyro_bias.hpp"

#include <cmath>
#include <string>

#include "fit_common.hpp"

namespace insd::calibration {

ImuStats imu_stats(std::span<const ImuSample> samples) {
  ImuStats s;
  Eigen::Vector3d g2 = Eigen::Vector3d::Zero(), a2 = Eigen::Vector3d::Zero();
  for (const ImuSample& x : samples) {
    const Eigen::Vector3d g(x.gyro_rad_s[0], x.gyro_rad_s[1], x.gyro_rad_s[2]);
    const Eigen::Vector3d a(x.accel_m_s2[0], x.accel_m_s2[1], x.accel_m_s2[2]);
    if (!g.allFinite() || !a.allFinite()) continue;
    ++s.n;
    navmath::welford_add(s.n, s.gyro_mean_rad_s, g2, g);
    navmath::welford_add(s.n, s.accel_mean_m_s2, a2, a);
  }
  s.gyro_std_rad_s = navmath::welford_std(s.n, g2);
  s.accel_std_m_s2 = navmath::welford_std(s.n, a2);
  return s;
}

Outcome<GyroBias> estimate_gyro_bias(std::span<const ImuSample> samples, const navmath::RestConfig& rest) {
  using detail::fmt;
  GyroBias out;
  out.stats = imu_stats(samples);
  if (out.stats.n < kMinGyroSamples) {
    return Outcome<GyroBias>::refuse("only " + std::to_string(out.stats.n) +
                                     " valid IMU samples; record at least " +
                                     std::to_string(kMinGyroSamples) + " (a few seconds) at rest");
  }
  const double gyro_std = out.stats.gyro_std_rad_s.maxCoeff();
  const double accel_std = out.stats.accel_std_m_s2.maxCoeff();
  if (!out.stats.at_rest(rest)) {
    return Outcome<GyroBias>::refuse(
        "the device moved during the recording (gyro std " + fmt(gyro_std, 4) + " rad/s, limit " +
        fmt(rest.gyro_max_rad_s, 4) + "; accel std " + fmt(accel_std, 3) + " m/s^2, limit " +
        fmt(rest.accel_max_m_s2, 3) + "): put it on a still surface, do not touch it, and record again");
  }
  out.bias_rad_s = out.stats.gyro_mean_rad_s;
  out.bias_sigma_rad_s = out.stats.gyro_std_rad_s / std::sqrt(static_cast<double>(out.stats.n));
  return Outcome<GyroBias>::ok(out);
}

}  // namespace insd::calibration
