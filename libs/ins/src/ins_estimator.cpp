#include "insd/ins/ins_estimator.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "insd/ins/error_state.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

namespace wgs84 = navmath::wgs84;

// The filter's AlignedBy is the records' AlignmentKind in the same order.
static_assert(static_cast<int>(AlignedBy::kStaticRest) == static_cast<int>(AlignmentKind::kStatic));
static_assert(static_cast<int>(AlignedBy::kGravityAveraged) ==
              static_cast<int>(AlignmentKind::kGravityAveraged));
static_assert(static_cast<int>(AlignedBy::kGnssVelocity) == static_cast<int>(AlignmentKind::kGnssVelocity));
static_assert(static_cast<int>(AlignedBy::kGnssCourse) == static_cast<int>(AlignmentKind::kGnssCourse));
static_assert(static_cast<int>(AlignedBy::kHandover) == static_cast<int>(AlignmentKind::kHandover));

InsSite site_of(const insd::SiteInfo& site) {
  InsSite s;
  s.field_ned_uT = navmath::to_eigen(site.field_ned_uT);
  s.declination_rad = site.declination_rad;
  s.origin_lat_deg = site.origin_lat_deg;
  s.origin_lon_deg = site.origin_lon_deg;
  s.origin_alt_m = site.origin_alt_m;
  s.gnss_error_tau_s = site.gnss_error_tau_s;
  s.gnss_error_sigma_m = site.gnss_error_sigma_m;
  return s;
}

GnssInput gnss_input_of(const insd::GnssFix& fix) {
  GnssInput in;
  in.t_ns = fix.t_ns;
  in.latency_ns = fix.latency_ns;
  // The fix type is the authority on whether there is a position: an RMC/GNS-only receiver, or a
  // source that fills GnssFix directly (the simulator), leaves the GGA quality at 0.
  in.has_position = fix.fix_type != FixType::kNone;
  in.is_3d = fix.fix_type == FixType::k3D;
  in.lat_deg = fix.lat_deg;
  in.lon_deg = fix.lon_deg;
  in.alt_hae_m = fix.alt_hae_m;
  in.alt_msl_m = fix.alt_msl_m;
  in.hdop = static_cast<double>(fix.hdop);
  in.vdop = static_cast<double>(fix.vdop);
  in.has_velocity = (fix.flags & kGnssHasVelocity) != 0;
  in.speed_m_s = fix.speed_m_s;
  in.course_deg = fix.course_deg;
  in.has_vel_down = (fix.flags & kGnssHasVerticalVelocity) != 0;
  in.vel_down_m_s = fix.vel_down_m_s;
  return in;
}

InsHandover handover_of(const insd::NavState& from) {
  InsHandover h;
  h.attitude_valid = (from.validity & kNavAttitudeValid) != 0;
  h.q_nb = navmath::to_eigen(from.q_nb);
  h.heading_valid = (from.validity & kNavHeadingValid) != 0;
  h.velocity_valid = (from.validity & kNavVelocityValid) != 0;
  h.v_ned_m_s = navmath::to_eigen(from.v_ned_m_s);
  h.gyro_bias_rad_s = navmath::to_eigen(from.gyro_bias_rad_s);
  h.accel_bias_m_s2 = navmath::to_eigen(from.accel_bias_m_s2);
  h.origin_lat_deg = from.origin_lat_deg;
  h.origin_lon_deg = from.origin_lon_deg;
  h.origin_alt_m = from.origin_alt_m;
  h.position_valid = (from.validity & kNavPositionValid) != 0;
  h.lat_deg = from.lat_deg;
  h.lon_deg = from.lon_deg;
  h.alt_m = from.alt_m;
  h.pos_var_m2 = navmath::to_eigen(from.pos_var_m2);
  return h;
}

insd::Status InsEstimator::configure(const insd::PluginConfig& config) {
  InsParams p{};
  insd::Status st = load_ins_params(config.options, config.site, p);
  if (!st) return st;
  configure(p, config.site);
  return insd::Status::ok();
}

void InsEstimator::configure(const InsParams& params, const insd::SiteInfo& site) {
  filter_.configure(params, site_of(site));
}

void InsEstimator::on_imu(const insd::ImuSample& s) {
  if ((s.flags & (kImuGyroValid | kImuAccelValid)) != (kImuGyroValid | kImuAccelValid) ||
      !filter_.on_imu(s.t_ns, navmath::to_eigen(s.gyro_rad_s), navmath::to_eigen(s.accel_m_s2))) {
    ++dropped_;
  }
}

void InsEstimator::on_mag(const insd::MagSample& m) {
  if ((m.flags & kMagValid) == 0 || !filter_.on_mag(m.t_ns, navmath::to_eigen(m.mag_uT))) {
    ++dropped_;
  }
}

void InsEstimator::on_gnss(const insd::GnssFix& fix) {
  // A fix without a position says nothing (the assembler already counted malformed sentences).
  if (!filter_.on_gnss(gnss_input_of(fix))) return;
  // The filter's height is ellipsoidal, or the MSL one itself when the receiver gives no geoid
  // separation (ins_filter.cpp fix_altitude): keep the latest separation for NavState.alt_msl_m.
  if (std::isfinite(fix.alt_hae_m) && std::isfinite(fix.alt_msl_m)) {
    geoid_separation_m_ = fix.alt_hae_m - fix.alt_msl_m;
  } else if (std::isfinite(fix.alt_msl_m)) {
    geoid_separation_m_ = 0.0;
  }
}

void InsEstimator::on_baro(const insd::BaroSample& b) {
  if ((b.flags & kBaroValid) == 0 || !filter_.on_baro(b.t_ns, b.pressure_pa, b.temperature_degc)) {
    ++dropped_;
  }
}

void InsEstimator::output(insd::NavState& out) const {
  const InsState& st = filter_.state();
  out.t_ns = st.t_imu_ns;
  out.utc_ns = 0;  // the runtime's (core/utc_mapping.hpp): one UTC for every estimator
  const FullState& x = st.kf.x;
  const Eigen::Quaterniond q = filter_.attitude();
  out.q_nb = navmath::to_array(q);
  out.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
  out.rate_rad_s = navmath::to_array(st.gyro - x.gyro_bias_rad_s);
  out.gyro_bias_rad_s = navmath::to_array(x.gyro_bias_rad_s);
  out.accel_bias_m_s2 = navmath::to_array(x.accel_bias_m_s2);
  const StateVec d = st.kf.p.diagonal();
  out.att_var_rad2 = {d(kAtt), d(kAtt + 1), d(kAtt + 2)};
  out.gyro_bias_var = {d(kGyroBias), d(kGyroBias + 1), d(kGyroBias + 2)};
  out.accel_bias_var = {d(kAccelBias), d(kAccelBias + 1), d(kAccelBias + 2)};
  out.validity = 0;
  out.health = 0;
  if (st.aligned) {
    out.validity |= kNavAttitudeValid;
    if (st.heading_known) out.validity |= kNavHeadingValid;
  }
  if (filter_.velocity_known()) {
    out.validity |= kNavVelocityValid;
    out.v_ned_m_s = navmath::to_array(x.nav.v_ned_m_s);
    out.vel_var_m2_s2 = {d(kVel), d(kVel + 1), d(kVel + 2)};
  } else {
    out.v_ned_m_s = kNaN3;
    out.vel_var_m2_s2 = kNaN3;
  }
  if (st.aligned && st.position_known) {
    out.validity |= kNavPositionValid;
    out.lat_deg = navmath::rad_to_deg(x.nav.lat_rad);
    out.lon_deg = navmath::rad_to_deg(x.nav.lon_rad);
    out.alt_m = x.nav.alt_m;
    out.alt_msl_m = x.nav.alt_m - geoid_separation_m_;  // NaN until a fix gave the separation
    out.p_ned_m = navmath::to_array(
        wgs84::ned_from_geodetic(st.origin, {x.nav.lat_rad, x.nav.lon_rad, x.nav.alt_m}));
    out.pos_var_m2 = {d(kPos), d(kPos + 1), d(kPos + 2)};
    if (filter_.dead_reckoning()) out.health |= kHealthDeadReckoning;
  } else {
    out.lat_deg = out.lon_deg = out.alt_m = out.alt_msl_m = kNaN;
    out.p_ned_m = kNaN3;
    out.pos_var_m2 = kNaN3;
  }
  // The local position: continuous, from the INS's own start point (local_position.hpp).
  const LocalPosition& odom = filter_.local_position();
  if (odom.started()) {
    out.odom_ned_m = navmath::to_array(odom.ned_m());
    out.odom_var_m2 = navmath::to_array(odom.var_m2());
  } else {
    out.odom_ned_m = out.odom_var_m2 = kNaN3;
  }
  double hat_m = kNaN, hat_var_m2 = kNaN;
  if (st.aligned && filter_.height_above_takeoff(hat_m, hat_var_m2)) {
    out.height_above_takeoff_m = hat_m;
    out.height_above_takeoff_var_m2 = hat_var_m2;
  } else {
    out.height_above_takeoff_m = out.height_above_takeoff_var_m2 = kNaN;
  }
  if (filter_.params().drag && st.aligned) {
    out.wind_ned_m_s = {x.wind_ne_m_s.x(), x.wind_ne_m_s.y(), 0.0};
  } else {
    out.wind_ned_m_s = kNaN3;
  }
  if (st.origin_set) {
    out.origin_lat_deg = navmath::rad_to_deg(st.origin.lat_rad);
    out.origin_lon_deg = navmath::rad_to_deg(st.origin.lon_rad);
    out.origin_alt_m = st.origin.alt_m;
  } else {
    out.origin_lat_deg = out.origin_lon_deg = out.origin_alt_m = kNaN;
  }
  if (!st.aligned || !st.heading_known) out.health |= kHealthInitialising;
  if (st.at_rest) out.health |= kHealthAtRest;
  if (st.gnss_rejected) out.health |= kHealthGnssRejected;
  if (st.mag_rejected) out.health |= kHealthMagRejected;
  if (st.mag_disturbed) out.health |= kHealthMagDisturbed;
  if (!st.mag_seen) out.health |= kHealthNoMag;
  if (st.numerical_fault) out.health |= kHealthNumericalFault;
  out.mag_test_ratio = st.mag_ratio;
  out.gnss_pos_test_ratio = st.pos_ratio;
  out.gnss_vel_test_ratio = st.vel_ratio;
  out.accel_test_ratio = std::numeric_limits<float>::quiet_NaN();
  const InsFilter::AlignmentStatus a = filter_.alignment_status();
  out.alignment = static_cast<std::uint8_t>(a.by);  // AlignedBy follows AlignmentKind's order
  unsigned wait = 0;
  if (a.wait_gnss) wait |= kAlignWaitGnss;
  if (a.wait_heading) wait |= kAlignWaitHeading;
  if (a.wait_gravity) wait |= kAlignWaitGravity;
  if (a.wait_speed) wait |= kAlignWaitSpeed;
  out.alignment_wait = static_cast<std::uint8_t>(wait);
  std::memset(out.estimator, 0, sizeof(out.estimator));
  std::memcpy(out.estimator, "ekf/ins", 7);
}

void InsEstimator::reinitialise(const insd::NavState& from) {
  filter_.reinitialise(handover_of(from));
}

}  // namespace insd::ins
