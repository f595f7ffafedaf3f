// Feeds records to an attitude core the way the plugins do: the sample time comes from the
// stamps (SampleClock), with the nominal step for the first sample and for gaps.
#pragma once

#include <utility>

#include <Eigen/Geometry>

#include "insd/attitude/nav_output.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/records.hpp"

namespace insd::attitude::testing {

template <class Core>
struct StampedCore {
  // `core_args` go to the core's constructor (none: its defaults).
  template <class... CoreArgs>
  explicit StampedCore(double rate_hz, CoreArgs&&... core_args)
      : filter(std::forward<CoreArgs>(core_args)...), nominal_dt_s(1.0 / rate_hz) {}
  void on_imu(const insd::ImuSample& s) {
    const double dt = imu_clock.step(s.t_ns, nominal_dt_s, 0.5);
    if (dt > 0.0) {
      filter.update_imu(navmath::to_eigen(s.gyro_rad_s), navmath::to_eigen(s.accel_m_s2), dt);
    }
  }
  void on_mag(const insd::MagSample& s) {
    const double dt = mag_clock.step(s.t_ns, nominal_dt_s, 1.0);
    if (dt > 0.0) filter.update_mag(navmath::to_eigen(s.mag_uT), dt);
  }
  Eigen::Quaterniond q_nb() const { return filter.q_nb(); }
  Core filter;
  SampleClock imu_clock, mag_clock;
  double nominal_dt_s;
};

}  // namespace insd::attitude::testing
