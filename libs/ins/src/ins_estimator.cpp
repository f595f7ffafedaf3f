#include "insd/ins/ins_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "insd/ins/alignment.hpp"
#include "insd/ins/observations.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::ins {

namespace wgs84 = navmath::wgs84;
using Eigen::Matrix2d;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kNsToS = 1e-9;
constexpr double kMaxImuGap_s = 0.5;      // a longer gap is a restart of the stream, not a step
constexpr double kKnownRecentGnss_s = 1.5;

bool finite3(const Vector3d& v) { return v.allFinite(); }

bool has_vertical_velocity(const insd::GnssFix& f) {
  return (f.flags & kGnssHasVerticalVelocity) != 0 && std::isfinite(f.vel_down_m_s);
}

std::int64_t period_ns(double rate_hz) { return static_cast<std::int64_t>(1e9 / rate_hz); }

}  // namespace

insd::Status InsEstimator::configure(const insd::PluginConfig& config) {
  InsParams p{};
  insd::Status st = load_ins_params(config.options, p);
  if (!st) return st;
  configure(p, config.site);
  return insd::Status::ok();
}

void InsEstimator::configure(const InsParams& params, const insd::SiteInfo& site) {
  params_ = params;
  site_ = site;
  q_.gyro_rad_s_sqrt_hz = params_.gyro_noise_rad_s_sqrt_hz;
  q_.accel_m_s2_sqrt_hz = params_.accel_noise_m_s2_sqrt_hz;
  q_.gyro_bias_rad_s2_sqrt_hz = params_.gyro_bias_walk_rad_s2_sqrt_hz;
  q_.accel_bias_m_s3_sqrt_hz = params_.accel_bias_walk_m_s3_sqrt_hz;
  field_ref_n_uT_ = navmath::to_eigen(site.field_ned_uT);
  // Declination: the option, else the site's, else the reference field's own, else none.
  if (std::isfinite(params_.declination_deg)) {
    declination_rad_ = navmath::deg_to_rad(params_.declination_deg);
  } else if (std::isfinite(site.declination_rad)) {
    declination_rad_ = site.declination_rad;
  } else if (finite3(field_ref_n_uT_)) {
    declination_rad_ = std::atan2(field_ref_n_uT_.y(), field_ref_n_uT_.x());
  } else {
    declination_rad_ = 0.0;
  }
  RestDetector::Thresholds thr;
  thr.window_s = params_.rest_window_s;
  thr.gyro_std_rad_s = params_.rest_gyro_std_rad_s;
  thr.accel_std_m_s2 = params_.rest_accel_std_m_s2;
  thr.accel_shift_m_s2 = params_.rest_accel_shift_m_s2;
  rest_.configure(thr);
  reset_state();
}

void InsEstimator::reset_state() {
  kf_ = ErrorStateFilter{};
  biases_seeded_ = false;
  rest_.reset();
  aligned_ = heading_known_ = position_known_ = at_rest_ = false;
  origin_set_ = false;
  const double olat = std::isfinite(params_.origin_lat_deg) ? params_.origin_lat_deg
                                                            : site_.origin_lat_deg;
  const double olon = std::isfinite(params_.origin_lon_deg) ? params_.origin_lon_deg
                                                            : site_.origin_lon_deg;
  const double oalt = std::isfinite(params_.origin_alt_m) ? params_.origin_alt_m
                                                          : site_.origin_alt_m;
  if (std::isfinite(olat) && std::isfinite(olon)) {
    origin_ = {navmath::deg_to_rad(olat), navmath::deg_to_rad(olon),
               std::isfinite(oalt) ? oalt : 0.0};
    origin_set_ = true;
    // Until a fix says otherwise, gravity and Earth rate are evaluated at the origin.
    kf_.x.nav.lat_rad = origin_.lat_rad;
    kf_.x.nav.lon_rad = origin_.lon_rad;
    kf_.x.nav.alt_m = origin_.alt_m;
  }
  have_imu_ = false;
  t_imu_ns_ = 0;
  gyro_.setZero();
  accel_.setZero();
  accel_n_.setZero();
  f_integral_.setZero();
  f_time_s_ = 0.0;
  n_marks_ = next_mark_ = 0;
  mag_seen_ = mag_disturbed_ = mag_rejected_ = false;
  mag_mean_b_.setZero();
  t_mag_update_ns_ = 0;
  t_gnss_accept_ns_ = 0;
  last_gnss_speed_m_s_ = kNaN;
  rejections_in_row_ = 0;
  gnss_rejected_ = false;
  t_rest_update_ns_ = t_nhc_ns_ = 0;
  numerical_fault_ = false;
  have_fix_before_alignment_ = false;
  mag_ratio_ = pos_ratio_ = vel_ratio_ = std::numeric_limits<float>::quiet_NaN();
}

void InsEstimator::initialise_covariance() {
  StateMat& p = kf_.p;
  p.setZero();
  const double tilt = navmath::deg_to_rad(params_.align_tilt_sigma_deg);
  const double head = heading_known_ ? navmath::deg_to_rad(params_.align_heading_sigma_deg)
                                     : navmath::deg_to_rad(params_.align_heading_sigma_deg) * 4.0;
  p(kAtt + 0, kAtt + 0) = p(kAtt + 1, kAtt + 1) = tilt * tilt;
  p(kAtt + 2, kAtt + 2) = head * head;
  // Leveling reads gravity through the accelerometer, bias included, so the tilt it gives is off
  // by the horizontal bias over g: dtheta_N = b_E / g, dtheta_E = -b_N / g (b in NED). Tilt and
  // accelerometer bias therefore start correlated, and whatever is learnt of one corrects the other;
  // align_tilt_sigma_deg is the leveling's error beyond that (noise, GNSS-derived acceleration).
  const double ba0 = biases_seeded_ ? params_.accel_bias_seeded_m_s2 : params_.accel_bias_init_m_s2;
  const double bg0 = biases_seeded_ ? params_.gyro_bias_seeded_rad_s : params_.gyro_bias_init_rad_s;
  const double g = earth_terms(kf_.x.nav).g_n.z();
  const Matrix3d r_nb = kf_.x.nav.q_nb.toRotationMatrix();
  Matrix3d tilt_per_bias = Matrix3d::Zero();
  tilt_per_bias.row(0) = r_nb.row(1) / g;
  tilt_per_bias.row(1) = -r_nb.row(0) / g;
  p.block<3, 3>(kAtt, kAtt) += (ba0 * ba0) * tilt_per_bias * tilt_per_bias.transpose();
  p.block<3, 3>(kAtt, kAccelBias) = (ba0 * ba0) * tilt_per_bias;
  p.block<3, 3>(kAccelBias, kAtt) = (ba0 * ba0) * tilt_per_bias.transpose();
  const double sv = at_rest_ ? 0.1 : 2.0 * params_.gnss_vel_noise_m_s + 0.5;
  for (int i = 0; i < 3; ++i) {
    p(kVel + i, kVel + i) = sv * sv;
    p(kPos + i, kPos + i) = 100.0;  // replaced by the first fix's own variance
    p(kGyroBias + i, kGyroBias + i) = bg0 * bg0;
    p(kAccelBias + i, kAccelBias + i) = ba0 * ba0;
  }
}

void InsEstimator::align(const Eigen::Quaterniond& q_nb, bool heading_known) {
  kf_.x.nav.q_nb = q_nb.normalized();
  aligned_ = true;
  heading_known_ = heading_known;
  initialise_covariance();
}

void InsEstimator::set_heading(double yaw_rad) {
  const Vector3d rpy = navmath::euler_from_quat(kf_.x.nav.q_nb);
  kf_.x.nav.q_nb = navmath::quat_from_euler(rpy.x(), rpy.y(), yaw_rad);
  // The heading is new: forget its correlations with everything else.
  const double head = navmath::deg_to_rad(params_.align_heading_sigma_deg);
  kf_.p.row(kAtt + 2).setZero();
  kf_.p.col(kAtt + 2).setZero();
  kf_.p(kAtt + 2, kAtt + 2) = head * head;
  heading_known_ = true;
}

// ------------------------------------------------------------------------------------------------
// IMU

void InsEstimator::on_imu(const insd::ImuSample& s) {
  const Vector3d gyro = navmath::to_eigen(s.gyro_rad_s);
  const Vector3d accel = navmath::to_eigen(s.accel_m_s2);
  if ((s.flags & (kImuGyroValid | kImuAccelValid)) != (kImuGyroValid | kImuAccelValid) ||
      !finite3(gyro) || !finite3(accel)) {
    ++dropped_;
    return;
  }
  if (!have_imu_) {
    have_imu_ = true;
    t_imu_ns_ = s.t_ns;
    gyro_ = gyro;
    accel_ = accel;
    return;
  }
  const double dt = static_cast<double>(s.t_ns - t_imu_ns_) * kNsToS;
  if (dt <= 0.0) {  // out of order or repeated: the step cannot be integrated
    ++dropped_;
    return;
  }
  t_imu_ns_ = s.t_ns;
  gyro_ = gyro;
  accel_ = accel;
  if (dt > kMaxImuGap_s) return;  // resume from here: the gap cannot be integrated

  rest_.update(gyro, accel, dt);
  if (!aligned_) {
    f_integral_ += accel * dt;
    f_time_s_ += dt;
  }

  // Rest needs a quiet IMU and, where known, small estimated and GNSS speeds.
  bool rest = rest_.at_rest();
  // The estimated speed must allow rest too, within its own uncertainty (after a long outage the
  // velocity may be off, and the IMU's quiet is then the better witness).
  const double speed_sd = std::sqrt(std::max(0.0, kf_.p(kVel, kVel) + kf_.p(kVel + 1, kVel + 1)));
  if (aligned_ && kf_.x.nav.v_ned_m_s.head<2>().norm() > params_.rest_max_speed_m_s + 3.0 * speed_sd) {
    rest = false;
  }
  if (std::isfinite(last_gnss_speed_m_s_) &&
      static_cast<double>(s.t_ns - t_gnss_speed_ns_) * kNsToS < kKnownRecentGnss_s &&
      last_gnss_speed_m_s_ > params_.rest_max_speed_m_s) {
    rest = false;
  }
  at_rest_ = rest;

  if (!aligned_) {
    if (at_rest_ && rest_.rest_duration_s() >= params_.align_static_s) {
      // Level with the bias removed where one is already known (seeded from an earlier run).
      const RollPitch rp =
          level_from_specific_force(rest_.accel_mean_m_s2() - kf_.x.accel_bias_m_s2);
      bool heading = false;
      double yaw = 0.0;
      if (mag_seen_ && params_.mag_heading) {
        yaw = navmath::wrap_pi(tilt_compensated_heading(mag_mean_b_, rp.roll_rad, rp.pitch_rad) +
                               declination_rad_);
        heading = true;
      }
      kf_.x.nav.v_ned_m_s.setZero();
      align(navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, yaw), heading);
      // A fix taken during this rest still says where the vehicle is.
      const double rested_since_fix_s =
          static_cast<double>(s.t_ns - fix_before_alignment_.t_ns) * kNsToS;
      if (have_fix_before_alignment_ && rested_since_fix_s <= rest_.rest_duration_s()) {
        initialise_position(fix_before_alignment_);
        t_gnss_accept_ns_ = s.t_ns;
      }
    }
    return;
  }

  const Vector3d v_before = kf_.x.nav.v_ned_m_s;
  kf_.predict(gyro, accel, dt, q_);
  accel_n_ = (kf_.x.nav.v_ned_m_s - v_before) / dt;

  if (at_rest_ && params_.zupt &&
      s.t_ns - t_rest_update_ns_ >= period_ns(10.0)) {
    apply_rest_updates();
    t_rest_update_ns_ = s.t_ns;
  }
  if (params_.nhc && s.t_ns - t_nhc_ns_ >= period_ns(params_.nhc_rate_hz)) {
    apply_nhc();
    t_nhc_ns_ = s.t_ns;
  }
  check_numerics();
}

void InsEstimator::apply_rest_updates() {
  const Observation<3> zv = observe_velocity_ned(kf_.x);
  const Matrix3d rv = Matrix3d::Identity() * (params_.zupt_noise_m_s * params_.zupt_noise_m_s);
  kf_.update<3>(-zv.predicted, zv.h, rv, 1e6);
  // Zero angular rate: the rest window's mean gyro is the bias plus the Earth's rate.
  const Observation<3> zr = observe_gyro_at_rest(kf_.x);
  const Matrix3d rr = Matrix3d::Identity() * (params_.zaru_noise_rad_s * params_.zaru_noise_rad_s);
  kf_.update<3>(rest_.gyro_mean_rad_s() - zr.predicted, zr.h, rr, 1e6);
}

void InsEstimator::apply_nhc() {
  const Observation<2> o = observe_body_lateral_vertical_velocity(kf_.x);
  const Vector2d var(params_.nhc_noise_m_s * params_.nhc_noise_m_s,
                     params_.nhc_vertical_noise_m_s * params_.nhc_vertical_noise_m_s);
  const Matrix2d r = var.asDiagonal();
  kf_.update<2>(-o.predicted, o.h, r, 1e6);
}

void InsEstimator::check_numerics() {
  if (kf_.x.nav.v_ned_m_s.allFinite() && kf_.p.allFinite() &&
      std::isfinite(kf_.x.nav.lat_rad) && std::isfinite(kf_.x.nav.alt_m) &&
      std::abs(kf_.x.nav.q_nb.norm() - 1.0) < 1e-6) {
    return;
  }
  // Start again from scratch rather than publish garbage; the flag stays up until realigned.
  const std::int64_t t = t_imu_ns_;
  reset_state();
  t_imu_ns_ = t;
  numerical_fault_ = true;
}

// ------------------------------------------------------------------------------------------------
// Magnetometer

void InsEstimator::on_mag(const insd::MagSample& m) {
  const Vector3d mag_b = navmath::to_eigen(m.mag_uT);
  if ((m.flags & kMagValid) == 0 || !finite3(mag_b) || mag_b.norm() < 1e-3) {
    ++dropped_;
    return;
  }
  // A short running mean for the static alignment's heading.
  mag_mean_b_ = mag_seen_ ? (0.9 * mag_mean_b_ + 0.1 * mag_b).eval() : mag_b;
  mag_seen_ = true;
  if (!aligned_ || !params_.mag_heading) return;
  if (m.t_ns - t_mag_update_ns_ < period_ns(params_.mag_rate_hz)) return;
  t_mag_update_ns_ = m.t_ns;

  // Disturbance gate: norm and dip against the site's reference field, where known.
  mag_disturbed_ = false;
  if (finite3(field_ref_n_uT_)) {
    const FieldShape ref = field_shape(field_ref_n_uT_);
    const FieldShape now = field_shape(kf_.x.nav.q_nb * mag_b);
    mag_disturbed_ =
        std::abs(now.norm - ref.norm) > params_.mag_norm_tolerance * ref.norm ||
        std::abs(now.dip_rad - ref.dip_rad) > navmath::deg_to_rad(params_.mag_dip_tolerance_deg);
  }
  if (mag_disturbed_) {
    mag_rejected_ = true;
    return;
  }
  const Vector3d rpy = navmath::euler_from_quat(kf_.x.nav.q_nb);
  const double yaw_meas =
      tilt_compensated_heading(mag_b, rpy.x(), rpy.y()) + declination_rad_;  // eq. (9)
  if (!heading_known_) {
    set_heading(navmath::wrap_pi(yaw_meas));
    return;
  }
  const Observation<1> o = observe_yaw_minus_mag_heading(kf_.x, mag_b, declination_rad_);
  Eigen::Matrix<double, 1, 1> innov;
  innov(0) = -o.predicted(0);  // measured: zero
  Eigen::Matrix<double, 1, 1> r;
  const double sd = navmath::deg_to_rad(params_.mag_heading_noise_deg);
  r(0) = sd * sd;
  const UpdateResult res = kf_.update<1>(innov, o.h, r, 1.0);
  mag_ratio_ = static_cast<float>(res.test_ratio);
  mag_rejected_ = !res.accepted;
}

// ------------------------------------------------------------------------------------------------
// GNSS

InsEstimator::FixSigmas InsEstimator::fix_sigmas(const insd::GnssFix& fix) const {
  const double hdop = std::isfinite(fix.hdop) ? static_cast<double>(fix.hdop) : 2.0;
  const double vdop = std::isfinite(fix.vdop) ? static_cast<double>(fix.vdop)
                                              : hdop * params_.gnss_vdop_per_hdop;
  return {hdop * params_.gnss_uere_m, vdop * params_.gnss_uere_m};
}

InsEstimator::FixAltitude InsEstimator::fix_altitude(const insd::GnssFix& fix) {
  // Up to ~100 m of geoid separation when only the height above mean sea level is known.
  constexpr double kUnknownGeoid_m = 30.0;
  FixAltitude a;
  if (fix.fix_type != FixType::k3D) return a;
  if (std::isfinite(fix.alt_hae_m)) {
    a = {true, fix.alt_hae_m, 0.0};
  } else if (std::isfinite(fix.alt_msl_m)) {
    a = {true, fix.alt_msl_m, kUnknownGeoid_m * kUnknownGeoid_m};
  }
  return a;
}

wgs84::Geodetic InsEstimator::antenna_of(const insd::GnssFix& fix, const FixAltitude& alt) const {
  return {navmath::deg_to_rad(fix.lat_deg), navmath::deg_to_rad(fix.lon_deg),
          alt.known ? alt.alt_m : kf_.x.nav.alt_m};
}

void InsEstimator::initialise_position(const insd::GnssFix& fix) {
  const FixSigmas s = fix_sigmas(fix);
  const FixAltitude alt = fix_altitude(fix);
  set_position(antenna_of(fix, alt), s.h_m * s.h_m, s.v_m * s.v_m + alt.geoid_var_m2);
}

void InsEstimator::set_position(const wgs84::Geodetic& ant, double var_h_m2, double var_v_m2) {
  kf_.x.nav.lat_rad = ant.lat_rad;
  kf_.x.nav.lon_rad = ant.lon_rad;
  kf_.x.nav.alt_m = ant.alt_m;
  // The IMU sits at -lever from the antenna.
  displace(kf_.x.nav, -(kf_.x.nav.q_nb * params_.lever_arm_m));
  kf_.p.block<3, kStates>(kPos, 0).setZero();
  kf_.p.block<kStates, 3>(0, kPos).setZero();
  kf_.p(kPos, kPos) = kf_.p(kPos + 1, kPos + 1) = var_h_m2;
  kf_.p(kPos + 2, kPos + 2) = var_v_m2;
  position_known_ = true;
  if (!origin_set_) {
    origin_ = {ant.lat_rad, ant.lon_rad, ant.alt_m};
    origin_set_ = true;
  }
}

InsEstimator::AveragedFix InsEstimator::average_recent_fixes(const insd::GnssFix& fix,
                                                             const wgs84::Geodetic& ant,
                                                             const FixAltitude& alt,
                                                             const Vector2d& v_ne) const {
  // A second of fixes: long enough to average GNSS noise, short enough that the trapezoid's
  // error under changing acceleration (jerk x dt^3 / 12) stays centimetres.
  constexpr double kWindow_s = 1.05;
  // GGA/RMC give no vertical velocity: a ground vehicle's climb over that second is its grade
  // times its speed, a few tenths of a m/s; counted as noise on the older altitudes.
  constexpr double kUnknownClimb_m_s = 0.5;
  const FixSigmas s = fix_sigmas(fix);
  const double sh = s.h_m, sv = s.v_m;
  const bool has_alt = alt.known;
  NavSolution ref;
  ref.lat_rad = ant.lat_rad;
  ref.lon_rad = ant.lon_rad;
  ref.alt_m = ant.alt_m;
  double w_h = 1.0 / (sh * sh), w_v = has_alt ? 1.0 / (sv * sv) : 0.0;
  Vector2d sum_h = Vector2d::Zero();
  double sum_v = 0.0;
  for (int i = 0; i < n_marks_; ++i) {
    const VelocityMark& m = marks_[static_cast<std::size_t>(i)];
    const double dt = static_cast<double>(fix.t_ns - m.t_ns) * kNsToS;
    if (!(dt > 0.0 && dt <= kWindow_s)) continue;
    const Vector3d d = local_offset_ned(ref, m.antenna.lat_rad, m.antenna.lon_rad,
                                        m.has_alt ? m.antenna.alt_m : ant.alt_m);
    const Vector2d moved = d.head<2>() + 0.5 * (m.v_ne + v_ne) * dt;
    const double sv_dt = params_.gnss_vel_noise_m_s * dt;
    const double w = 1.0 / (m.var_h_m2 + sv_dt * sv_dt);
    sum_h += w * moved;
    w_h += w;
    if (has_alt && m.has_alt) {
      const double climb = kUnknownClimb_m_s * dt;
      const double wv = 1.0 / (m.var_v_m2 + climb * climb);
      sum_v += wv * d.z();
      w_v += wv;
    }
  }
  NavSolution mean = ref;
  displace(mean, Vector3d(sum_h.x() / w_h, sum_h.y() / w_h, has_alt ? sum_v / w_v : 0.0));
  AveragedFix out;
  out.antenna = {mean.lat_rad, mean.lon_rad, mean.alt_m};
  out.var_h_m2 = 1.0 / w_h;
  // The geoid term is common to every fix averaged: it stays whole.
  out.var_v_m2 = (has_alt ? 1.0 / w_v : sv * sv) + alt.geoid_var_m2;
  return out;
}

bool InsEstimator::try_in_motion_alignment(const insd::GnssFix& fix, const Vector2d& v_ne) {
  // The velocity change since a fix about a second ago gives the mean acceleration (two fixes
  // 0.2 s apart would turn 0.05 m/s of velocity noise into 2 deg of tilt); the specific force
  // integrated over the same interval carries gravity plus that acceleration.
  constexpr double kBaseline_s = 1.0, kMinBaseline_s = 0.3;
  if (v_ne.norm() < params_.align_speed_m_s) return false;
  const VelocityMark* best = nullptr;
  double best_dt = 0.0;
  for (int i = 0; i < n_marks_; ++i) {
    const VelocityMark& m = marks_[static_cast<std::size_t>(i)];
    const double dt = static_cast<double>(fix.t_ns - m.t_ns) * kNsToS;
    if (dt >= kMinBaseline_s && dt <= kBaseline_s + 0.05 && dt > best_dt) {
      best = &m;
      best_dt = dt;
    }
  }
  if (best == nullptr || f_time_s_ - best->f_time_s <= 0.0) return false;
  const Vector2d dv = v_ne - best->v_ne;
  const Vector3d a_n(dv.x() / best_dt, dv.y() / best_dt, 0.0);
  const Vector3d f_mean = (f_integral_ - best->f_integral) / (f_time_s_ - best->f_time_s);
  const double yaw = std::atan2(v_ne.y(), v_ne.x());  // heading = course (no sideslip)
  const RollPitch rp = level_in_motion(f_mean - kf_.x.accel_bias_m_s2, a_n, yaw);
  // Velocity now: the fix's velocity moved on by the acceleration over the reception delay.
  const double lag = std::clamp(
      static_cast<double>(t_imu_ns_ - fix.t_ns) * kNsToS + params_.gnss_latency_s, 0.0, 1.0);
  const double v_down = has_vertical_velocity(fix) ? fix.vel_down_m_s : 0.0;
  kf_.x.nav.v_ned_m_s = Vector3d(v_ne.x(), v_ne.y(), v_down) + a_n * lag;
  align(navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, yaw), true);
  return true;
}

void InsEstimator::on_gnss(const insd::GnssFix& fix) {
  // The fix type is the authority on whether there is a position: an RMC/GNS-only receiver, or a
  // source that fills GnssFix directly (the simulator), leaves the GGA quality at 0.
  if (fix.fix_type == FixType::kNone || !std::isfinite(fix.lat_deg) ||
      !std::isfinite(fix.lon_deg) || std::abs(fix.lat_deg) > 90.0 ||
      std::abs(fix.lon_deg) > 180.0) {
    return;  // no position in it (the assembler already counted malformed sentences)
  }
  if (fix.utc_ns != 0 && (fix.flags & kGnssHasUtcDate) != 0) {
    utc_minus_mono_ns_ =
        fix.utc_ns - (fix.t_ns - static_cast<std::int64_t>(params_.gnss_latency_s * 1e9));
    have_utc_ = true;
  }
  const bool has_vel = (fix.flags & kGnssHasVelocity) != 0 && std::isfinite(fix.speed_m_s) &&
                       std::isfinite(fix.course_deg);
  Vector2d v_ne = Vector2d::Zero();
  if (has_vel) {
    const double c = navmath::deg_to_rad(fix.course_deg);
    v_ne = {fix.speed_m_s * std::cos(c), fix.speed_m_s * std::sin(c)};
    last_gnss_speed_m_s_ = fix.speed_m_s;
    t_gnss_speed_ns_ = fix.t_ns;
  }
  const FixAltitude alt = fix_altitude(fix);
  const bool has_alt = alt.known;
  const wgs84::Geodetic ant = antenna_of(fix, alt);
  const FixSigmas s = fix_sigmas(fix);

  if (!aligned_) {
    fix_before_alignment_ = fix;
    have_fix_before_alignment_ = true;
    if (has_vel && try_in_motion_alignment(fix, v_ne)) {
      const AveragedFix avg = average_recent_fixes(fix, ant, alt, v_ne);
      set_position(avg.antenna, avg.var_h_m2, avg.var_v_m2);
      t_gnss_accept_ns_ = fix.t_ns;
    }
    if (has_vel) {
      marks_[static_cast<std::size_t>(next_mark_)] = {fix.t_ns, v_ne, f_integral_, f_time_s_, ant,
                                                      has_alt, s.h_m * s.h_m, s.v_m * s.v_m};
      next_mark_ = (next_mark_ + 1) % kVelocityMarks;
      n_marks_ = std::min(n_marks_ + 1, kVelocityMarks);
    }
    return;
  }

  if (!heading_known_) {
    if (has_vel && v_ne.norm() >= params_.align_speed_m_s) {
      set_heading(std::atan2(v_ne.y(), v_ne.x()));
      kf_.x.nav.v_ned_m_s.head<2>() = v_ne;
    }
  }
  if (!position_known_) {
    initialise_position(fix);
    t_gnss_accept_ns_ = fix.t_ns;
    return;
  }

  // The fix describes the antenna at its epoch, `lag` before the newest IMU sample.
  const double lag = std::clamp(
      static_cast<double>(t_imu_ns_ - fix.t_ns) * kNsToS + params_.gnss_latency_s, 0.0, 1.0);
  const double sh = s.h_m, sv = s.v_m;
  const Vector3d z = local_offset_ned(kf_.x.nav, ant.lat_rad, ant.lon_rad, ant.alt_m);
  const Observation<3> op = observe_antenna_position(kf_.x, kf_.x.nav, params_.lever_arm_m);
  const Vector3d innov = z - (op.predicted - kf_.x.nav.v_ned_m_s * lag);
  UpdateResult rp;
  if (has_alt) {
    const Eigen::Vector3d var(sh * sh, sh * sh, sv * sv + alt.geoid_var_m2);
    rp = kf_.update<3>(innov, op.h, var.asDiagonal().toDenseMatrix(), params_.gnss_gate_scale);
  } else {
    rp = kf_.update<2>(innov.head<2>(), op.h.topRows<2>(), Matrix2d::Identity() * (sh * sh),
                       params_.gnss_gate_scale);
  }
  pos_ratio_ = static_cast<float>(rp.test_ratio);

  bool vel_ok = true;
  const bool has_vel_down = has_vel && has_vertical_velocity(fix);
  const double s2 = params_.gnss_vel_noise_m_s * params_.gnss_vel_noise_m_s;
  UpdateResult rv;
  if (has_vel_down) {
    // A receiver's vertical velocity is worse than its horizontal by about VDOP / HDOP.
    const Observation<3> ov = observe_antenna_velocity_ned(kf_.x, gyro_, params_.lever_arm_m);
    const Vector3d vinnov = Vector3d(v_ne.x(), v_ne.y(), fix.vel_down_m_s) - (ov.predicted - accel_n_ * lag);
    const double k = params_.gnss_vdop_per_hdop;
    const Vector3d var(s2, s2, s2 * k * k);
    rv = kf_.update<3>(vinnov, ov.h, var.asDiagonal().toDenseMatrix(), params_.gnss_gate_scale);
  } else if (has_vel) {
    const Observation<2> ov = observe_antenna_velocity_ne(kf_.x, gyro_, params_.lever_arm_m);
    const Vector2d vinnov = v_ne - (ov.predicted - accel_n_.head<2>() * lag);
    rv = kf_.update<2>(vinnov, ov.h, Matrix2d::Identity() * s2, params_.gnss_gate_scale);
  }
  if (has_vel) {
    vel_ratio_ = static_cast<float>(rv.test_ratio);
    vel_ok = rv.accepted;
  }
  gnss_rejected_ = !rp.accepted || !vel_ok;
  if (rp.accepted) {
    rejections_in_row_ = 0;
    t_gnss_accept_ns_ = fix.t_ns;
  } else if (++rejections_in_row_ >= params_.gnss_reset_after_rejections) {
    // The inertial solution has left the GNSS for good: believe the receiver again.
    initialise_position(fix);
    if (has_vel) kf_.x.nav.v_ned_m_s.head<2>() = v_ne;
    for (int i = 0; i < 3; ++i) kf_.p(kVel + i, kVel + i) += 1.0;
    rejections_in_row_ = 0;
    t_gnss_accept_ns_ = fix.t_ns;
  }
  check_numerics();
}

// ------------------------------------------------------------------------------------------------
// Output and failover

void InsEstimator::output(insd::NavState& out) const {
  out.t_ns = t_imu_ns_;
  out.utc_ns = have_utc_ ? t_imu_ns_ + utc_minus_mono_ns_ : 0;
  const FullState& x = kf_.x;
  Eigen::Quaterniond q = x.nav.q_nb;
  if (!aligned_) {
    // Attitude only, from the accelerometer's current leveling.
    const RollPitch rp = level_from_specific_force(rest_.accel_mean_m_s2());
    q = navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, 0.0);
  }
  out.q_nb = navmath::to_array(q);
  out.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
  out.rate_rad_s = navmath::to_array(gyro_ - x.gyro_bias_rad_s);
  out.gyro_bias_rad_s = navmath::to_array(x.gyro_bias_rad_s);
  out.accel_bias_m_s2 = navmath::to_array(x.accel_bias_m_s2);
  const StateVec d = kf_.p.diagonal();
  out.att_var_rad2 = {d(kAtt), d(kAtt + 1), d(kAtt + 2)};
  out.gyro_bias_var = {d(kGyroBias), d(kGyroBias + 1), d(kGyroBias + 2)};
  out.accel_bias_var = {d(kAccelBias), d(kAccelBias + 1), d(kAccelBias + 2)};
  out.validity = 0;
  out.health = 0;
  if (aligned_) {
    out.validity |= kNavAttitudeValid;
    if (heading_known_) out.validity |= kNavHeadingValid;
  }
  const bool vel_valid = aligned_ && heading_known_ && (position_known_ || at_rest_);
  if (vel_valid) {
    out.validity |= kNavVelocityValid;
    out.v_ned_m_s = navmath::to_array(x.nav.v_ned_m_s);
    out.vel_var_m2_s2 = {d(kVel), d(kVel + 1), d(kVel + 2)};
  } else {
    out.v_ned_m_s = kNaN3;
    out.vel_var_m2_s2 = kNaN3;
  }
  if (aligned_ && position_known_) {
    out.validity |= kNavPositionValid;
    out.lat_deg = navmath::rad_to_deg(x.nav.lat_rad);
    out.lon_deg = navmath::rad_to_deg(x.nav.lon_rad);
    out.alt_m = x.nav.alt_m;
    out.p_ned_m = navmath::to_array(
        wgs84::ned_from_geodetic(origin_, {x.nav.lat_rad, x.nav.lon_rad, x.nav.alt_m}));
    out.pos_var_m2 = {d(kPos), d(kPos + 1), d(kPos + 2)};
    if (static_cast<double>(t_imu_ns_ - t_gnss_accept_ns_) * kNsToS > params_.gnss_timeout_s) {
      out.health |= kHealthDeadReckoning;
    }
  } else {
    out.lat_deg = out.lon_deg = out.alt_m = kNaN;
    out.p_ned_m = kNaN3;
    out.pos_var_m2 = kNaN3;
  }
  if (origin_set_) {
    out.origin_lat_deg = navmath::rad_to_deg(origin_.lat_rad);
    out.origin_lon_deg = navmath::rad_to_deg(origin_.lon_rad);
    out.origin_alt_m = origin_.alt_m;
  } else {
    out.origin_lat_deg = out.origin_lon_deg = out.origin_alt_m = kNaN;
  }
  if (have_utc_) out.validity |= kNavUtcFromGnss;
  if (!aligned_ || !heading_known_) out.health |= kHealthInitialising;
  if (at_rest_) out.health |= kHealthAtRest;
  if (gnss_rejected_) out.health |= kHealthGnssRejected;
  if (mag_rejected_) out.health |= kHealthMagRejected;
  if (mag_disturbed_) out.health |= kHealthMagDisturbed;
  if (!mag_seen_) out.health |= kHealthNoMag;
  if (numerical_fault_) out.health |= kHealthNumericalFault;
  out.mag_test_ratio = mag_ratio_;
  out.gnss_pos_test_ratio = pos_ratio_;
  out.gnss_vel_test_ratio = vel_ratio_;
  out.accel_test_ratio = std::numeric_limits<float>::quiet_NaN();
  std::memset(out.estimator, 0, sizeof(out.estimator));
  std::memcpy(out.estimator, "ekf/ins", 7);
}

void InsEstimator::reinitialise(const insd::NavState& from) {
  const std::int64_t t = t_imu_ns_;
  const bool had_imu = have_imu_;
  const Vector3d gyro = gyro_, accel = accel_;
  reset_state();
  have_imu_ = had_imu;
  t_imu_ns_ = t;
  gyro_ = gyro;
  accel_ = accel;
  if ((from.validity & kNavAttitudeValid) == 0) return;
  Eigen::Quaterniond q = navmath::to_eigen(from.q_nb);
  if (!std::isfinite(q.norm()) || q.norm() < 0.5) return;
  const Vector3d v = navmath::to_eigen(from.v_ned_m_s);
  kf_.x.nav.v_ned_m_s = (from.validity & kNavVelocityValid) && finite3(v) ? v : Vector3d::Zero();
  const Vector3d bg = navmath::to_eigen(from.gyro_bias_rad_s);
  const Vector3d ba = navmath::to_eigen(from.accel_bias_m_s2);
  if (finite3(bg)) kf_.x.gyro_bias_rad_s = bg;
  if (finite3(ba)) kf_.x.accel_bias_m_s2 = ba;
  if (std::isfinite(from.origin_lat_deg) && std::isfinite(from.origin_lon_deg) && !origin_set_) {
    origin_ = {navmath::deg_to_rad(from.origin_lat_deg), navmath::deg_to_rad(from.origin_lon_deg),
               std::isfinite(from.origin_alt_m) ? from.origin_alt_m : 0.0};
    origin_set_ = true;
  }
  align(q, (from.validity & kNavHeadingValid) != 0);
  if ((from.validity & kNavPositionValid) && std::isfinite(from.lat_deg) &&
      std::isfinite(from.lon_deg) && std::isfinite(from.alt_m)) {
    kf_.x.nav.lat_rad = navmath::deg_to_rad(from.lat_deg);
    kf_.x.nav.lon_rad = navmath::deg_to_rad(from.lon_deg);
    kf_.x.nav.alt_m = from.alt_m;
    position_known_ = true;
    for (int i = 0; i < 3; ++i) {
      const double var = std::isfinite(from.pos_var_m2[i]) ? from.pos_var_m2[i] : 25.0;
      kf_.p(kPos + i, kPos + i) = std::max(var, 1.0);
    }
    t_gnss_accept_ns_ = t;
  }
}

}  // namespace insd::ins
