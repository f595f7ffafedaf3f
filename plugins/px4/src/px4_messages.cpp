#include "insd/px4/px4_messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "insd/local_position.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::px4 {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

bool finite3(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

// A vector as floats when every element is finite, else all NaN (PX4: "NaN if invalid").
void put3(const Vec3& v, bool valid, float (&out)[3]) {
  const bool ok = valid && finite3(v);
  for (int i = 0; i < 3; ++i) out[i] = ok ? static_cast<float>(v[static_cast<std::size_t>(i)]) : kNaNf;
}

}  // namespace

std::int8_t px4_quality(const NavState& nav) {
  if ((nav.validity & kNavAttitudeValid) == 0) return 0;
  if ((nav.health & kHealthNumericalFault) != 0) return 1;
  if ((nav.health & kHealthInitialising) != 0) return 10;
  if ((nav.health & kHealthDeadReckoning) != 0) return 25;
  constexpr std::uint32_t kDegraded =
      kHealthGnssRejected | kHealthMagRejected | kHealthMagDisturbed | kHealthCovarianceBound;
  if ((nav.health & kDegraded) != 0) return 50;
  if (nav.active != 0) return 75;
  return 100;
}

Vec3 body_orientation_variance(const Quat& q_nb, const Vec3& att_var_ned_rad2) {
  const Eigen::Matrix3d r = navmath::to_eigen(q_nb).normalized().toRotationMatrix();
  const Eigen::Vector3d v = navmath::to_eigen(att_var_ned_rad2);
  // (R^T D R)_ii = sum_j R_ji^2 d_j
  const Eigen::Vector3d body = r.cwiseAbs2().transpose() * v;
  return {body.x(), body.y(), body.z()};
}

void fill_vehicle_odometry(const NavState& nav, std::uint64_t timestamp_us, std::uint64_t sample_us,
                           px4_msgs_msg_dds__VehicleOdometry_& out) {
  out.timestamp = timestamp_us;
  out.timestamp_sample = sample_us;
  const bool attitude = (nav.validity & kNavAttitudeValid) != 0;
  // NED only when yaw is referenced to north; otherwise the world frame's heading is insd's own
  // arbitrary one, which is what PX4 calls FRD (EKF2 then estimates the yaw offset itself).
  out.pose_frame = (nav.validity & kNavHeadingValid) != 0 ? kPoseFrameNed : kPoseFrameFrd;

  // Position in insd's continuous local frame: odom_ned_m when finite, else p_ned_m
  // (insd/local_position.hpp states the rule once for every odometry output).
  const LocalPosition local = local_position(nav);
  put3(local.p_ned_m, local.valid, out.position);
  put3(local.var_m2, local.valid, out.position_variance);

  const bool q_ok = attitude && std::isfinite(nav.q_nb[0]) && std::isfinite(nav.q_nb[1]) &&
                    std::isfinite(nav.q_nb[2]) && std::isfinite(nav.q_nb[3]);
  for (int i = 0; i < 4; ++i) out.q[i] = q_ok ? static_cast<float>(nav.q_nb[static_cast<std::size_t>(i)]) : kNaNf;
  const bool att_var_ok = q_ok && finite3(nav.att_var_rad2);
  put3(att_var_ok ? body_orientation_variance(nav.q_nb, nav.att_var_rad2) : kNaN3, att_var_ok,
       out.orientation_variance);

  out.velocity_frame = kVelocityFrameNed;
  const bool velocity = (nav.validity & kNavVelocityValid) != 0;
  put3(nav.v_ned_m_s, velocity, out.velocity);
  put3(nav.vel_var_m2_s2, velocity, out.velocity_variance);

  // The bias-corrected rate needs the gyro bias the attitude solution carries.
  put3(nav.rate_rad_s, attitude, out.angular_velocity);

  out.reset_counter = nav.reset_counter;
  out.quality = px4_quality(nav);
}

bool fill_aux_global_position(const NavState& nav, std::uint64_t timestamp_us, std::uint64_t sample_us,
                              std::uint8_t id, px4_msgs_msg_dds__AuxGlobalPosition_& out) {
  const bool position = (nav.validity & kNavPositionValid) != 0 && std::isfinite(nav.lat_deg) &&
                        std::isfinite(nav.lon_deg);
  if (!position) return false;
  out.timestamp = timestamp_us;
  out.timestamp_sample = sample_us;
  out.id = id;
  out.source = kAgpSourceEstimator;
  out.lat = nav.lat_deg;
  out.lon = nav.lon_deg;
  out.alt = std::isfinite(nav.alt_msl_m) ? static_cast<float>(nav.alt_msl_m) : kNaNf;
  // EKF2 applies eph to north and east alike: the larger of the two keeps it honest on both.
  const double h_var = std::max(nav.pos_var_m2[0], nav.pos_var_m2[1]);
  out.eph = std::isfinite(h_var) && h_var >= 0.0 ? static_cast<float>(std::sqrt(h_var)) : kNaNf;
  const double v_var = nav.pos_var_m2[2];
  out.epv = std::isfinite(v_var) && v_var >= 0.0 && std::isfinite(nav.alt_msl_m) ? static_cast<float>(std::sqrt(v_var))
                                                                                   : kNaNf;
  out.lat_lon_reset_counter = nav.reset_counter;
  return true;
}

}  // namespace insd::px4
