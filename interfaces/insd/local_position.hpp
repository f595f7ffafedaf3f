// The position an autopilot's odometry input gets from a NavState: the one rule every odometry
// output (dds `odom`, px4_dds VehicleOdometry, ardupilot_dds `ap/tf`, mavlink ODOMETRY) applies.
//
// Rule: `odom_ned_m` (the continuous local position, ABI 6) when all three components are finite,
// with `odom_var_m2`; otherwise `p_ned_m` with `pos_var_m2` when the position is valid and finite;
// otherwise none. Why: an odometry consumer (EKF2 external vision, EKF3 ExternalNav, a ROS `odom`
// frame) integrates the position as a local track and takes a jump for motion; `odom_ned_m` never
// jumps (not at a GNSS correction, not at a failover), `p_ned_m` does. An estimator that does not
// keep a local position leaves `odom_ned_m` NaN and the outputs carry `p_ned_m` as before.
#pragma once

#include <cmath>

#include "insd/records.hpp"

namespace insd {

struct LocalPosition {
  bool valid = false;
  bool continuous = false;  // true: from odom_ned_m; false: p_ned_m (or none)
  Vec3 p_ned_m = kNaN3;
  Vec3 var_m2 = kNaN3;      // NaN when the estimator gives none
};

inline LocalPosition local_position(const NavState& nav) {
  auto finite = [](const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); };
  if (finite(nav.odom_ned_m)) return {true, true, nav.odom_ned_m, nav.odom_var_m2};
  if ((nav.validity & kNavPositionValid) != 0 && finite(nav.p_ned_m)) return {true, false, nav.p_ned_m, nav.pos_var_m2};
  return {};
}

}  // namespace insd
