#include "insd/mavlink_sink/odometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "insd/local_position.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::mavlink_sink {
namespace {

using mavlink::kHeartbeat;
using mavlink::kOdometry;
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
float f32(double x) { return static_cast<float>(x); }

}  // namespace

bool publishable(const NavState& nav) {
  return (nav.validity & kNavAttitudeValid) != 0 && (nav.health & kHealthInitialising) == 0;
}

std::int8_t quality_percent(const NavState& nav) {
  if (!publishable(nav) || (nav.health & kHealthNumericalFault) != 0) return -1;
  // ArduPilot fuses x, y, z and q as one pose once quality >= VISO_QUAL_MIN (default 0): a message
  // without a position (NaN) must say "failed", or EKF3 would take the NaN. The position is the
  // one odometry_payload sends (local_position: odom_ned_m, else p_ned_m).
  if (!local_position(nav).valid || (nav.validity & kNavVelocityValid) == 0) return -1;
  int q = 100;
  if ((nav.health & kHealthGnssRejected) != 0) q -= 20;
  if ((nav.health & (kHealthMagRejected | kHealthMagDisturbed)) != 0) q -= 10;
  if ((nav.health & kHealthCovarianceBound) != 0) q -= 30;
  if ((nav.health & kHealthAccelRejected) != 0) q -= 5;
  if (nav.active != 0) q = std::min(q, 50);  // the fallback estimator: no position fusion of its own quality
  if ((nav.health & kHealthDeadReckoning) != 0) q = std::min(q, 30);
  if ((nav.validity & kNavHeadingValid) == 0) q = std::min(q, 20);
  return static_cast<std::int8_t>(std::clamp(q, 1, 100));
}

std::uint8_t system_status(const NavState& nav) {
  if ((nav.health & kHealthNumericalFault) != 0) return mavlink::kMavStateCritical;
  return publishable(nav) ? mavlink::kMavStateActive : mavlink::kMavStateStandby;
}

OdometryPayload odometry_payload(const NavState& nav) {
  OdometryPayload p;
  const Eigen::Quaterniond q_nb = navmath::to_eigen(nav.q_nb).normalized();
  const Eigen::Matrix3d r_nb = q_nb.toRotationMatrix();
  // The continuous local position: odom_ned_m when finite, else p_ned_m (insd/local_position.hpp
  // states the rule once for every odometry output).
  const LocalPosition local = local_position(nav);
  const bool pos_ok = local.valid;
  const bool vel_ok = (nav.validity & kNavVelocityValid) != 0 && finite(nav.v_ned_m_s);

  p.put(kOdometry.offset_of("time_usec"), static_cast<std::uint64_t>(nav.t_ns < 0 ? 0 : nav.t_ns / 1000));
  p.put(kOdometry.offset_of("frame_id"), mavlink::kMavFrameLocalFrd);
  p.put(kOdometry.offset_of("child_frame_id"), mavlink::kMavFrameBodyFrd);
  p.put(kOdometry.offset_of("x"), pos_ok ? f32(local.p_ned_m[0]) : kNaNf);
  p.put(kOdometry.offset_of("y"), pos_ok ? f32(local.p_ned_m[1]) : kNaNf);
  p.put(kOdometry.offset_of("z"), pos_ok ? f32(local.p_ned_m[2]) : kNaNf);
  p.put(kOdometry.offset_of("q"), std::array{f32(q_nb.w()), f32(q_nb.x()), f32(q_nb.y()), f32(q_nb.z())});
  const Eigen::Vector3d v_body = r_nb.transpose() * navmath::to_eigen(nav.v_ned_m_s);
  p.put(kOdometry.offset_of("vx"), vel_ok ? f32(v_body.x()) : kNaNf);
  p.put(kOdometry.offset_of("vy"), vel_ok ? f32(v_body.y()) : kNaNf);
  p.put(kOdometry.offset_of("vz"), vel_ok ? f32(v_body.z()) : kNaNf);
  p.put(kOdometry.offset_of("rollspeed"), f32(nav.rate_rad_s[0]));
  p.put(kOdometry.offset_of("pitchspeed"), f32(nav.rate_rad_s[1]));
  p.put(kOdometry.offset_of("yawspeed"), f32(nav.rate_rad_s[2]));

  // Upper triangles, row-major: element (r, c) with r <= c sits at r*6 - r*(r-1)/2 + (c - r).
  auto at = [](int r, int c) { return static_cast<std::size_t>(r * 6 - r * (r - 1) / 2 + (c - r)); };
  std::array<float, 21> pose{};
  if (pos_ok && finite(local.var_m2) && finite(nav.att_var_rad2)) {
    for (int i = 0; i < 3; ++i) {
      pose[at(i, i)] = f32(local.var_m2[i]);
      pose[at(i + 3, i + 3)] = f32(nav.att_var_rad2[i]);
    }
  } else {
    pose[0] = kNaNf;
  }
  std::array<float, 21> velocity{};
  if (vel_ok && finite(nav.vel_var_m2_s2)) {
    const Eigen::Matrix3d p_body =
        r_nb.transpose() * navmath::to_eigen(nav.vel_var_m2_s2).asDiagonal() * r_nb;
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) velocity[at(r, c)] = f32(p_body(r, c));
    const Vec3 rate_var = finite(nav.gyro_bias_var) ? nav.gyro_bias_var : Vec3{kNaN, kNaN, kNaN};
    for (int i = 0; i < 3; ++i) velocity[at(i + 3, i + 3)] = f32(rate_var[i]);
  } else {
    velocity[0] = kNaNf;
  }
  p.put(kOdometry.offset_of("pose_covariance"), pose);
  p.put(kOdometry.offset_of("velocity_covariance"), velocity);
  p.put(kOdometry.offset_of("reset_counter"), nav.reset_counter);
  p.put(kOdometry.offset_of("estimator_type"), mavlink::kMavEstimatorTypeGpsIns);
  p.put(kOdometry.offset_of("quality"), quality_percent(nav));
  return p;
}

HeartbeatPayload heartbeat_payload(std::uint8_t mav_state) {
  HeartbeatPayload p;
  p.put(kHeartbeat.offset_of("type"), mavlink::kMavTypeOnboardController);
  p.put(kHeartbeat.offset_of("autopilot"), mavlink::kMavAutopilotInvalid);
  p.put(kHeartbeat.offset_of("base_mode"), std::uint8_t{0});
  p.put(kHeartbeat.offset_of("custom_mode"), std::uint32_t{0});
  p.put(kHeartbeat.offset_of("system_status"), mav_state);
  p.put(kHeartbeat.offset_of("mavlink_version"), mavlink::kMavlinkVersion);
  return p;
}

}  // namespace insd::mavlink_sink
