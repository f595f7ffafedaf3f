// NavStates for the MAVLink tests: a valid INS/GNSS estimate in a given attitude and motion; and
// a payload as one frame's bytes.
#pragma once

#include <array>
#include <cstring>
#include <span>
#include <vector>

#include "insd/mavlink/frame.hpp"
#include "insd/mavlink/messages.hpp"

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/records.hpp"

namespace insd::mavlink_test {

inline NavState valid_nav(std::int64_t t_ns, double roll_deg, double pitch_deg, double yaw_deg, Vec3 v_ned_m_s,
                          Vec3 p_ned_m) {
  NavState n{};
  n.t_ns = t_ns;
  n.q_nb = navmath::to_array(navmath::quat_from_euler(navmath::deg_to_rad(roll_deg), navmath::deg_to_rad(pitch_deg),
                                                      navmath::deg_to_rad(yaw_deg)));
  n.rate_rad_s = {0.1, -0.2, 0.3};
  n.v_ned_m_s = v_ned_m_s;
  n.p_ned_m = p_ned_m;
  n.att_var_rad2 = {1e-4, 2e-4, 3e-4};
  n.vel_var_m2_s2 = {0.01, 0.02, 0.03};
  n.pos_var_m2 = {1.0, 2.0, 3.0};
  n.gyro_bias_var = {1e-6, 2e-6, 3e-6};
  n.health = 0;
  n.validity = kNavAttitudeValid | kNavHeadingValid | kNavVelocityValid | kNavPositionValid;
  n.reset_counter = 7;
  std::strncpy(n.estimator, "ekf", sizeof(n.estimator) - 1);
  return n;
}

template <const auto& Def>
std::vector<std::uint8_t> encoded(const mavlink::Payload<Def>& p, std::uint8_t seq = 0) {
  std::array<std::uint8_t, mavlink::kMaxFrameLength> out{};
  const std::size_t n = mavlink::encode(p, mavlink::Address{1, mavlink::kMavCompIdVisualInertialOdometry}, seq, out);
  return {out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)};
}

}  // namespace insd::mavlink_test
