// What the runtime's and the reliability tests' stand-in estimators compute: the yaw of a level
// body from the gyro's z rate alone, published as a NavState (test_gyro, fault_est, steady_est).
#pragma once

#include <cmath>
#include <cstdint>

#include "insd/records.hpp"

namespace insd::test {

struct GyroYaw {
  void on_imu(const ImuSample& s) {
    if (last_t_ns != 0) yaw_rad += s.gyro_rad_s[2] * static_cast<double>(s.t_ns - last_t_ns) * 1e-9;
    last_t_ns = s.t_ns;
  }
  // The whole NavState: the attitude a yaw of yaw_rad about the down axis, healthy.
  void output(NavState& out) const {
    out = NavState{};
    out.t_ns = last_t_ns;
    out.q_nb = {std::cos(yaw_rad / 2), 0.0, 0.0, std::sin(yaw_rad / 2)};
    out.euler_rad = {0.0, 0.0, std::remainder(yaw_rad, 2 * M_PI)};
    out.health = 0;
  }

  std::int64_t last_t_ns = 0;
  double yaw_rad = 0;
};

}  // namespace insd::test
