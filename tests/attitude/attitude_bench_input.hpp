// The 9D input every attitude benchmark of bench_attitude replays (the insd cores and, when built
// with INSD_VQF_DIR, the official VQF), so their per-sample times compare in one run.
//
// A closed script at 100 Hz from the seed's chips (synthetic_imu.hpp: noise and biases): hold,
// then turns forth and back about each body axis, so the last sample's attitude is the first's and
// a benchmark can cycle through the samples without a jump. No rest phase long enough for the rest
// detectors after the first hold: this is the cost of the filters in motion.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "insd/navmath/rotation.hpp"
#include "synthetic_imu.hpp"

namespace insd::attitude::testing {

// The constant sample of the "imu" and "imu+mag" benchmarks (a body at rest, level).
inline const Eigen::Vector3d kBenchGyro_rad_s{0.01, -0.02, 0.03};
inline const Eigen::Vector3d kBenchAccel_m_s2{0.1, -0.2, -9.8};
inline const Eigen::Vector3d kBenchMag_uT{20.0, 1.0, 45.0};
inline constexpr double kBenchDt_s = 0.0035;

struct BenchSamples {
  std::vector<Eigen::Vector3d> gyro_rad_s, accel_m_s2, mag_uT;  // body FRD
  double dt_s = 0.01;
  std::size_t size() const { return gyro_rad_s.size(); }
};

inline BenchSamples bench_motion_9d() {
  const SensorModel model = seed_chips();
  SyntheticImu imu(model, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  BenchSamples out;
  out.dt_s = imu.dt_s();
  const auto segment = [&](const Eigen::Vector3d& omega_b_rad_s, int samples) {
    for (int k = 0; k < samples; ++k) {
      ImuSample s;
      MagSample m;
      imu.step(omega_b_rad_s, s, m);
      out.gyro_rad_s.push_back(navmath::to_eigen(s.gyro_rad_s));
      out.accel_m_s2.push_back(navmath::to_eigen(s.accel_m_s2));
      out.mag_uT.push_back(navmath::to_eigen(m.mag_uT));
    }
  };
  const double deg = 3.14159265358979323846 / 180.0;
  segment(Eigen::Vector3d::Zero(), 100);
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d omega = Eigen::Vector3d::Unit(axis) * (axis == 2 ? 60.0 : 30.0) * deg;
    segment(omega, 150);
    segment(-omega, 150);
  }
  return out;
}

}  // namespace insd::attitude::testing
