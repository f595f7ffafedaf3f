#include "insd/ins/seed_position.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "insd/ins/alignment.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/option_view.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::ins {

namespace wgs84 = navmath::wgs84;
using Eigen::Vector3d;

namespace {

using insd::OptionSpec;
using insd::OptionType;

constexpr OptionSpec kSeedOptions[] = {
    {.key = "accel_highpass_hz", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "cut-off of the high-pass filter on the acceleration (Hz)", .min = 1e-4, .max = 10.0},
    {.key = "velocity_highpass_hz", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "cut-off of the high-pass filter on the velocity (Hz)", .min = 1e-4, .max = 10.0},
    {.key = "sign_deadband_m_s", .type = OptionType::kFloat, .default_toml = "0.02",
     .meaning = "velocity below which no direction of travel is latched (m/s)", .min = 0.0, .max = 1.0},
    {.key = "tilt_gain", .type = OptionType::kFloat, .default_toml = "0.02",
     .meaning = "pull of roll/pitch towards the accelerometer (1/s)", .min = 0.0, .max = 10.0},
    {.key = "heading_gain", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "pull of heading towards the magnetometer (1/s)", .min = 0.0, .max = 10.0},
    {.key = "align_speed_m_s", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "GNSS speed above which the course gives the first heading (no magnetometer)", .min = 0.1, .max = 100.0},
    kRestWindowOption,
    kRestGyroStdOption,
    kRestAccelStdOption,
    {.key = "declination_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "magnetic declination (default: the site's)", .min = -180.0, .max = 180.0},
    {.key = "reanchor_on_fix", .type = OptionType::kBool, .default_toml = "false",
     .meaning = "add the displacement to the latest fix instead of the first (not in the paper)"},
};

}  // namespace

insd::OptionTable seed_options() { return insd::options_of(kSeedOptions); }

insd::Status load_seed_params(const toml::table& t, SeedParams& p) {
  const insd::Options o(t, seed_options());
  p.accel_highpass_hz = o.number("accel_highpass_hz");
  p.velocity_highpass_hz = o.number("velocity_highpass_hz");
  p.sign_deadband_m_s = o.number("sign_deadband_m_s");
  p.tilt_gain = o.number("tilt_gain");
  p.heading_gain = o.number("heading_gain");
  p.align_speed_m_s = o.number("align_speed_m_s");
  p.rest_window_s = o.number("rest_window_s");
  p.rest_gyro_std_rad_s = o.number("rest_gyro_std_rad_s");
  p.rest_accel_std_m_s2 = o.number("rest_accel_std_m_s2");
  p.declination_deg = o.maybe_number("declination_deg").value_or(kNaN);  // NaN: the site's
  p.reanchor_on_fix = o.flag("reanchor_on_fix");
  return insd::Status::ok();
}

// The declared defaults (kSeedOptions).
SeedParams::SeedParams() { (void)load_seed_params(toml::table{}, *this); }

insd::Status SeedPosition::configure(const insd::PluginConfig& config) {
  SeedParams p{};
  insd::Status st = load_seed_params(config.options, p);
  if (!st) return st;
  configure(p, config.site);
  return insd::Status::ok();
}

void SeedPosition::configure(const SeedParams& params, const insd::SiteInfo& site) {
  params_ = params;
  site_ = site;
  declination_rad_ = std::isfinite(params_.declination_deg)
                         ? navmath::deg_to_rad(params_.declination_deg)
                         : (std::isfinite(site.declination_rad) ? site.declination_rad : 0.0);
  rest_.configure(ins_rest_config(params_.rest_window_s, params_.rest_gyro_std_rad_s,
                                  params_.rest_accel_std_m_s2));
  hp_accel_.set_cutoff(params_.accel_highpass_hz);
  hp_vel_.set_cutoff(params_.velocity_highpass_hz);
  reset();
}

void SeedPosition::reset() {
  rest_.reset();
  hp_accel_.reset();
  hp_vel_.reset();
  have_imu_ = false;
  t_ns_ = 0;
  gyro_bias_.setZero();
  rate_b_.setZero();
  q_nb_.setIdentity();
  attitude_init_ = heading_init_ = mag_seen_ = false;
  heading_from_course_ = handed_over_ = false;
  v_int_b_.setZero();
  v_corr_b_.setZero();
  sign_latch_.setZero();
  disp_n_.setZero();
  anchored_ = false;
  origin_set_ = false;
  if (std::isfinite(site_.origin_lat_deg) && std::isfinite(site_.origin_lon_deg)) {
    origin_ = {navmath::deg_to_rad(site_.origin_lat_deg), navmath::deg_to_rad(site_.origin_lon_deg),
               std::isfinite(site_.origin_alt_m) ? site_.origin_alt_m : 0.0};
    origin_set_ = true;
  }
  g_m_s2_ = 9.80665;
}

void SeedPosition::attitude_step(const Vector3d& gyro, const Vector3d& accel, double dt) {
  if (!attitude_init_) {
    const RollPitch rp = level_from_specific_force(accel);
    q_nb_ = navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, 0.0);
    attitude_init_ = true;
  }
  q_nb_ = (q_nb_ * navmath::quat_exp((gyro - gyro_bias_) * dt)).normalized();
  Vector3d rpy = navmath::euler_from_quat(q_nb_);
  // Roll and pitch towards the accelerometer (the seed's EKF observation), heading towards the
  // magnetometer: a complementary filter with the seed's structure.
  const RollPitch acc = level_from_specific_force(accel);
  const double k_tilt = std::min(1.0, params_.tilt_gain * dt);
  rpy.x() += k_tilt * navmath::wrap_pi(acc.roll_rad - rpy.x());
  rpy.y() += k_tilt * navmath::wrap_pi(acc.pitch_rad - rpy.y());
  if (mag_seen_) {
    const double hed =
        tilt_compensated_heading(mag_b_, rpy.x(), rpy.y()) + declination_rad_;  // eq. (9)
    if (!heading_init_) {
      rpy.z() = hed;
      heading_init_ = true;
    } else {
      rpy.z() += std::min(1.0, params_.heading_gain * dt) * navmath::wrap_pi(hed - rpy.z());
    }
  }
  q_nb_ = navmath::quat_from_euler(rpy.x(), rpy.y(), navmath::wrap_pi(rpy.z()));
}

void SeedPosition::on_imu(const insd::ImuSample& s) {
  const Vector3d gyro = navmath::to_eigen(s.gyro_rad_s);
  const Vector3d accel = navmath::to_eigen(s.accel_m_s2);
  if (!gyro.allFinite() || !accel.allFinite()) return;
  if (!have_imu_) {
    have_imu_ = true;
    t_ns_ = s.t_ns;
    return;
  }
  const double dt = static_cast<double>(s.t_ns - t_ns_) * 1e-9;
  if (dt <= 0.0) return;
  t_ns_ = s.t_ns;
  if (dt > 0.5) return;
  rest_.update(gyro, accel, dt);
  if (rest_.at_rest() && rest_.rest_duration_s() > params_.rest_window_s) {
    gyro_bias_ = rest_.gyro_mean_rad_s();  // calibration at rest
  }
  attitude_step(gyro, accel, dt);
  rate_b_ = gyro - gyro_bias_;

  const Eigen::Matrix3d r_nb = q_nb_.toRotationMatrix();
  const Vector3d g_b = r_nb.transpose() * Vector3d(0.0, 0.0, g_m_s2_);  // eq. (11)
  // eq. (13)-(15) in FRD: a_Ib = f_b + g_b - (w + Omega) x v_b, (w + Omega) = gyro, eq. (14).
  const Vector3d a_ib = accel + g_b - rate_b_.cross(v_corr_b_);
  const Vector3d& a_hp = hp_accel_.update(a_ib, dt);
  v_int_b_ += a_hp * dt;
  const Vector3d& v_hp = hp_vel_.update(v_int_b_, dt);

  // Velocity sign correction (see the header).
  const bool rest = rest_.at_rest();
  for (int i = 0; i < 3; ++i) {
    double v = v_hp(i);
    const bool inside = std::abs(v) <= params_.sign_deadband_m_s;
    if (sign_latch_(i) == 0 && !inside) sign_latch_(i) = v > 0.0 ? 1 : -1;
    if (sign_latch_(i) != 0 && rest && inside) sign_latch_(i) = 0;  // stopped: forget the direction
    if (sign_latch_(i) == 0 || v * sign_latch_(i) < 0.0) v = 0.0;
    v_corr_b_(i) = v;
  }
  if (anchored_) disp_n_ += r_nb * v_corr_b_ * dt;
}

void SeedPosition::on_mag(const insd::MagSample& m) {
  const Vector3d b = navmath::to_eigen(m.mag_uT);
  if ((m.flags & kMagValid) == 0 || !b.allFinite() || b.norm() < 1e-3) return;
  mag_b_ = b;
  mag_seen_ = true;
}

void SeedPosition::on_gnss(const insd::GnssFix& fix) {
  if (fix.fix_type == FixType::kNone || !std::isfinite(fix.lat_deg) ||
      !std::isfinite(fix.lon_deg)) {
    return;
  }
  const double alt = std::isfinite(fix.alt_hae_m) ? fix.alt_hae_m
                                                  : (std::isfinite(fix.alt_msl_m) ? fix.alt_msl_m : 0.0);
  const wgs84::Geodetic g{navmath::deg_to_rad(fix.lat_deg), navmath::deg_to_rad(fix.lon_deg), alt};
  if (!heading_init_ && !mag_seen_ && (fix.flags & kGnssHasVelocity) &&
      std::isfinite(fix.speed_m_s) && fix.speed_m_s >= params_.align_speed_m_s) {
    const Vector3d rpy = navmath::euler_from_quat(q_nb_);
    q_nb_ = navmath::quat_from_euler(rpy.x(), rpy.y(), navmath::deg_to_rad(fix.course_deg));
    heading_init_ = true;
    heading_from_course_ = true;
  }
  if (!anchored_ || params_.reanchor_on_fix) {
    anchor_ = g;  // the first GPS fix is the point the displacement is added to
    anchored_ = true;
    disp_n_.setZero();
    g_m_s2_ = wgs84::normal_gravity_m_s2(g.lat_rad, g.alt_m);
    if (!origin_set_) {
      origin_ = g;
      origin_set_ = true;
    }
  }
}

void SeedPosition::output(insd::NavState& out) const {
  out.t_ns = t_ns_;
  out.utc_ns = 0;
  out.q_nb = navmath::to_array(q_nb_);
  out.euler_rad = navmath::to_array(navmath::euler_from_quat(q_nb_));
  out.rate_rad_s = navmath::to_array(rate_b_);
  out.gyro_bias_rad_s = navmath::to_array(gyro_bias_);
  out.accel_bias_m_s2 = {0.0, 0.0, 0.0};
  out.validity = attitude_init_ ? kNavAttitudeValid : 0u;
  if (heading_init_) out.validity |= kNavHeadingValid;
  out.health = (attitude_init_ && heading_init_) ? 0u : static_cast<std::uint32_t>(kHealthInitialising);
  if (!mag_seen_) out.health |= kHealthNoMag;
  if (rest_.at_rest()) out.health |= kHealthAtRest;
  out.v_ned_m_s = navmath::to_array(q_nb_ * v_corr_b_);
  out.validity |= kNavVelocityValid;
  if (anchored_) {
    const wgs84::Geodetic p = wgs84::geodetic_from_ned(anchor_, disp_n_);
    out.lat_deg = navmath::rad_to_deg(p.lat_rad);
    out.lon_deg = navmath::rad_to_deg(p.lon_rad);
    out.alt_m = p.alt_m;
    out.p_ned_m = navmath::to_array(wgs84::ned_from_geodetic(origin_, p));
    out.validity |= kNavPositionValid;
    out.health |= kHealthDeadReckoning;  // the seed never corrects the displacement
  } else {
    out.lat_deg = out.lon_deg = out.alt_m = kNaN;
    out.p_ned_m = kNaN3;
  }
  out.origin_lat_deg = origin_set_ ? navmath::rad_to_deg(origin_.lat_rad) : kNaN;
  out.origin_lon_deg = origin_set_ ? navmath::rad_to_deg(origin_.lon_rad) : kNaN;
  out.origin_alt_m = origin_set_ ? origin_.alt_m : kNaN;
  out.att_var_rad2 = out.vel_var_m2_s2 = out.pos_var_m2 = kNaN3;
  out.gyro_bias_var = out.accel_bias_var = kNaN3;
  // Levelled from the first sample, heading from the magnetometer (or the course at speed): the
  // seed's alignment is static; it waits for a heading and for the fix it adds its displacement to.
  out.alignment = static_cast<std::uint8_t>(
      !(attitude_init_ && heading_init_) ? AlignmentKind::kNone
      : heading_from_course_            ? AlignmentKind::kGnssCourse
      : handed_over_                    ? AlignmentKind::kHandover
                                        : AlignmentKind::kStatic);
  unsigned wait = 0;
  if (!anchored_) wait |= kAlignWaitGnss;
  if (!heading_init_ && !mag_seen_) wait |= kAlignWaitHeading | kAlignWaitSpeed;
  if (!attitude_init_) wait |= kAlignWaitGravity;
  out.alignment_wait = static_cast<std::uint8_t>(wait);
  std::memset(out.estimator, 0, sizeof(out.estimator));
  std::memcpy(out.estimator, "ekf/seed", 8);
}

void SeedPosition::reinitialise(const insd::NavState& from) {
  const std::int64_t t = t_ns_;
  const bool had = have_imu_;
  reset();
  have_imu_ = had;
  t_ns_ = t;
  if (from.validity & kNavAttitudeValid) {
    q_nb_ = navmath::to_eigen(from.q_nb).normalized();
    attitude_init_ = true;
    heading_init_ = (from.validity & kNavHeadingValid) != 0;
    handed_over_ = true;
  }
  if ((from.validity & kNavPositionValid) && std::isfinite(from.lat_deg) &&
      std::isfinite(from.lon_deg)) {
    anchor_ = {navmath::deg_to_rad(from.lat_deg), navmath::deg_to_rad(from.lon_deg),
               std::isfinite(from.alt_m) ? from.alt_m : 0.0};
    anchored_ = true;
    if (!origin_set_) {
      origin_ = anchor_;
      origin_set_ = true;
    }
  }
}

}  // namespace insd::ins
