#include "insd/sim/sim_source.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include "insd/fixed_name.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/sim/rotor_effects.hpp"
#include "insd/sim/sim_options.hpp"
#include "insd/sim/truth_model.hpp"
#include "insd/sim/utc.hpp"
#include "gnss_emitter.hpp"
#include "option_reader.hpp"
#include "run_helpers.hpp"
#include "sample_clock.hpp"

namespace insd::sim {

namespace {

constexpr double kStandardGravity_m_s2 = 9.80665;  // the datasheets' "g"

constexpr KindName<SegmentKind> kSegmentKinds[] = {{"straight", SegmentKind::kStraight},
                                                   {"turn", SegmentKind::kTurn},
                                                   {"slope", SegmentKind::kSlope},
                                                   {"stop", SegmentKind::kStop}};

Status parse_course(const toml::node* node, std::vector<Segment>& out) {
  return parse_segments(node, "course", kSegmentKinds, out,
                        [](const toml::table& table, const std::string& where, Segment& s) {
    const toml::table* t = &table;
    if (t->contains("speed_m_s")) {
      s.speed_m_s = as_number(t->get("speed_m_s"));
      if (!(s.speed_m_s >= 0.0)) return Status::error(where + "speed_m_s must be >= 0");
    }
    if (s.kind == SegmentKind::kTurn) {
      const double r = as_number(t->get("yaw_rate_deg_s"));
      if (!std::isfinite(r)) return Status::error(where + "a turn needs yaw_rate_deg_s");
      s.yaw_rate_rad_s = navmath::deg_to_rad(r);
    }
    if (s.kind == SegmentKind::kSlope) {
      const double p = as_number(t->get("pitch_deg"));
      if (!std::isfinite(p)) return Status::error(where + "a slope needs pitch_deg");
      s.pitch_rad = navmath::deg_to_rad(p);
    }
    return Status::ok();
  });
}

}  // namespace

Status SimSource::configure(const PluginConfig& config) {
  const OptionReader o(config.options, kSimOptions);
  SimSettings s;

  if (const toml::node* speed = o.node("speed"); speed != nullptr && speed->is_string()) {
    if (speed->value_or(std::string{}) != "max") {
      return Status::error("speed: expected a number or \"max\"");
    }
    s.max_speed = true;
  } else {
    s.speed = o.number("speed");
    if (!(s.speed > 0.0)) return Status::error("speed: expected a positive number or \"max\"");
  }
  s.duration_s = o.number("duration_s");
  if (!(s.duration_s >= 0.0)) return Status::error("duration_s: expected a number >= 0");
  if (o.node("seed") != nullptr) return Status::error("option 'seed' is now 'random_seed'");
  s.random_seed = static_cast<std::uint64_t>(o.integer("random_seed"));

  if (Status st = parse_course(o.node("course"), s.segments); !st) return st;
  s.max_accel_m_s2 = o.number("max_accel_m_s2");
  s.ramp_s = o.number("ramp_s");
  std::string course_error;
  if (!course_.build(s.segments, s.max_accel_m_s2, s.ramp_s, course_error)) {
    return Status::error("course: " + course_error);
  }

  s.origin_lat_deg = o.number("origin_lat_deg");
  s.origin_lon_deg = o.number("origin_lon_deg");
  s.origin_alt_m = o.number("origin_alt_m");
  s.initial_heading_rad = navmath::deg_to_rad(o.number("initial_heading_deg"));
  s.field_ned_uT = o.vec3("mag_field_ned_uT");
  if (!s.field_ned_uT.allFinite()) return Status::error("mag_field_ned_uT: expected 3 numbers");
  // Explicit option, else the simulated field's own declination.
  const std::optional<double> declination_deg = o.maybe_number("declination_deg");
  s.declination_rad = declination_deg ? navmath::deg_to_rad(*declination_deg)
                                      : std::atan2(s.field_ned_uT.y(), s.field_ned_uT.x());
  const std::string utc_text = o.text("start_utc");
  const std::optional<std::int64_t> utc = parse_utc_ns(utc_text);
  if (!utc) return Status::error("start_utc: \"" + utc_text + "\" is not YYYY-MM-DDTHH:MM:SSZ");
  s.start_utc_ns = *utc;

  s.imu_rate_hz = o.number("imu_rate_hz");
  s.mag_rate_hz = o.number("mag_rate_hz");
  s.gps_rate_hz = o.number("gps_rate_hz");
  s.mag_enabled = o.flag("mag_enabled");
  s.gps_enabled = o.flag("gps_enabled");
  s.gps_via_nmea = o.flag("gps_via_nmea");
  s.gps_first_fix_s = o.number("gps_first_fix_s");
  if (!(s.imu_rate_hz > 0.0) || !(s.mag_rate_hz > 0.0) || !(s.gps_rate_hz > 0.0)) {
    return Status::error("imu_rate_hz, mag_rate_hz and gps_rate_hz must be positive");
  }

  const bool ideal = o.flag("ideal_sensors");
  const double keep = ideal ? 0.0 : 1.0;
  const double deg = navmath::kDegToRad;
  const double ug = 1e-6 * kStandardGravity_m_s2, mg = 1e-3 * kStandardGravity_m_s2;
  // The chip imitated: its datasheet noise unless an option gives another (explicit > preset).
  s.imu_model = o.maybe_text("imu_model").value_or(o.text("vehicle") == "multirotor" ? "mpu9250" : "itg3200-adxl345");
  const ImuNoisePreset chip = imu_noise_preset(s.imu_model).value();  // a declared choice: in the table
  const auto given = [&](const char* key, double unit) -> std::optional<double> {
    if (const std::optional<double> v = o.maybe_number(key)) return *v * unit;
    return std::nullopt;
  };
  s.gyro.noise_std = keep * given("gyro_noise_density_deg_s_rthz", deg).value_or(chip.gyro_noise_rad_s_sqrt_hz) *
                     std::sqrt(s.imu_rate_hz);
  s.gyro.bias_sigma = keep * o.number("gyro_bias_sigma_deg_s") * deg;
  s.gyro.bias_rw = keep * given("gyro_bias_rw_deg_s_rts", deg).value_or(chip.gyro_bias_walk_rad_s2_sqrt_hz);
  s.gyro.scale_sigma = keep * o.number("gyro_scale_sigma");
  s.gyro.lsb = keep * o.number("gyro_lsb_deg_s") * deg;
  s.gyro.range = o.number("gyro_range_deg_s") * deg;

  s.accel.noise_std = keep * given("accel_noise_density_ug_rthz", ug).value_or(chip.accel_noise_m_s2_sqrt_hz) *
                      std::sqrt(s.imu_rate_hz);
  s.accel.bias_sigma = keep * o.number("accel_bias_sigma_mg") * mg;
  s.accel.bias_rw = keep * given("accel_bias_rw_ug_rts", ug).value_or(chip.accel_bias_walk_m_s3_sqrt_hz);
  s.accel.scale_sigma = keep * o.number("accel_scale_sigma");
  s.accel.lsb = keep * o.number("accel_lsb_mg") * mg;
  s.accel.range = o.number("accel_range_g") * kStandardGravity_m_s2;

  s.mag.noise_std = keep * o.number("mag_noise_uT");
  s.mag.lsb = keep * o.number("mag_lsb_uT");
  s.mag.range = o.number("mag_range_uT");
  s.mag_hard_iron_uT = o.vec3("mag_hard_iron_uT");
  s.mag_soft_iron = o.mat3("mag_soft_iron");
  if (!s.mag_hard_iron_uT.allFinite()) return Status::error("mag_hard_iron_uT: expected 3 numbers");
  if (!s.mag_soft_iron.allFinite() || std::abs(s.mag_soft_iron.determinant()) < 1e-6) {
    return Status::error("mag_soft_iron: expected an invertible 3x3 matrix");
  }

  s.gps.horizontal_sigma_m = keep * o.number("gps_pos_noise_m");
  s.gps.vertical_sigma_m = keep * o.number("gps_alt_noise_m");
  s.gps.correlation_time_s = o.number("gps_pos_corr_time_s");
  s.gps.velocity_sigma_m_s = keep * o.number("gps_vel_noise_m_s");
  s.gps.hdop = static_cast<float>(o.number("gps_hdop"));
  s.gps.satellites = static_cast<std::uint8_t>(std::clamp<std::int64_t>(o.integer("gps_satellites"), 0, 255));
  s.gps.geoid_separation_m = o.number("geoid_separation_m");

  s.multirotor = o.text("vehicle") == "multirotor";
  if (s.multirotor) {
    if (Status st = configure_multirotor(o, keep, s.uav, flight_); !st) return st;
  } else if (Status st = configure_robot_effects(o, s.robot); !st) {
    return st;
  }

  for (double v : {s.origin_lat_deg, s.origin_lon_deg, s.origin_alt_m, s.initial_heading_rad,
                   s.max_accel_m_s2, s.ramp_s, s.gps_first_fix_s, s.gyro.noise_std, s.accel.noise_std,
                   s.mag.noise_std, s.gps.horizontal_sigma_m, s.gps.correlation_time_s,
                   s.gps.geoid_separation_m}) {
    if (!std::isfinite(v)) return Status::error("an option has a missing or non-numeric value");
  }
  settings_ = std::move(s);
  return Status::ok();
}

SiteInfo SimSource::site_info() const {
  SiteInfo site;
  site.declination_rad = settings_.declination_rad;
  site.field_ned_uT = to_arr(settings_.field_ned_uT);
  site.origin_lat_deg = settings_.origin_lat_deg;
  site.origin_lon_deg = settings_.origin_lon_deg;
  site.origin_alt_m = settings_.origin_alt_m;
  site.body_frame = BodyFrame::kFrd;
  // The robot drives on wheels; the multirotor flies in every body direction.
  site.vehicle = settings_.multirotor ? VehicleKind::kMultirotor : VehicleKind::kGround;
  // The simulated receiver's wander is the GPS model's own Gauss-Markov process (gps_model.hpp);
  // a correlation time of 0 (or no error) is a white receiver: left unknown (NaN).
  if (settings_.gps.correlation_time_s > 0.0 && settings_.gps.horizontal_sigma_m > 0.0) {
    site.gnss_error_tau_s = settings_.gps.correlation_time_s;
    site.gnss_error_sigma_m = settings_.gps.horizontal_sigma_m;
  }
  copy_name(site.imu_model, settings_.imu_model);  // the estimators' noise preset
  return site;
}

std::int64_t SimSource::end_time_ns() const {
  double d = settings_.duration_s;
  if (d <= 0.0) {
    if (!settings_.max_speed) return std::numeric_limits<std::int64_t>::max();
    d = kDefaultMaxDuration_s;
  }
  return std::llround(d * 1e9);
}

bool SimSource::gnss_epoch(SourceContext& ctx, NmeaRoundTrip& nmea, SampleClock& clock, GnssFix* fix,
                           std::int64_t t, std::int64_t t_ns) const {
  if (fix == nullptr) {
    ctx.advance_watermark(t_ns);  // lockstep: nothing older than t is still to come from us
    clock.gps_done(t, false);
    return true;
  }
  GnssFix& f = *fix;
  f.t_ns = t_ns;
  f.utc_ns = true_utc_ns(settings_.start_utc_ns, t);
  f.source_id = ctx.source_id();
  if (settings_.gps_via_nmea && !nmea.pass(f, settings_.gps.geoid_separation_m, t_ns)) {
    ctx.count_malformed();  // our own sentences refused: a bug, counted, never pushed
  } else {
    f.latency_ns = 0;  // stamped at its epoch: no receiver delay (set after the NMEA round trip)
    if (!ctx.push(SensorRecord::of(f)) && ctx.lockstep()) return false;
  }
  clock.gps_done(t, true);
  return true;
}

Status SimSource::run(SourceContext& ctx) {
  if (settings_.multirotor) return run_multirotor(ctx);
  const SimSettings& s = settings_;
  const navmath::wgs84::Geodetic origin{navmath::deg_to_rad(s.origin_lat_deg),
                                        navmath::deg_to_rad(s.origin_lon_deg), s.origin_alt_m};
  TruthModel truth(&course_, origin, s.initial_heading_rad, s.field_ned_uT);

  std::mt19937_64 gyro_rng = stream(s.random_seed, 1), accel_rng = stream(s.random_seed, 2),
                  mag_rng = stream(s.random_seed, 3), gps_rng = stream(s.random_seed, 4);
  TriadErrorModel gyro(s.gyro, gyro_rng), accel(s.accel, accel_rng), mag(s.mag, mag_rng);
  GpsModel gps(s.gps, origin, gps_rng);
  const Eigen::Matrix3d soft_iron_distortion = s.mag_soft_iron.inverse();
  NmeaRoundTrip nmea(ctx.source_id());
  // The seed scenarios' additions (robot_effects.hpp); stream 5 as the multirotor's vibration.
  const RobotEffectSettings& fx = s.robot;
  std::mt19937_64 vibration_rng = stream(s.random_seed, 5);
  RotorEffects motors(fx.motors, vibration_rng);

  const std::uint16_t id = ctx.source_id();
  const double imu_dt_s = 1.0 / s.imu_rate_hz, mag_dt_s = 1.0 / s.mag_rate_hz;
  SampleClock clock(s, end_time_ns(), ctx);

  // Lockstep: push() returns false only when the service stops, so the run ends there.
  // Real time: false means the ring was full and the runtime counted the drop; carry on.
  auto push = [&](const SensorRecord& r) { return ctx.push(r) || !ctx.lockstep(); };

  std::int64_t t = 0;
  while (clock.next(ctx, t)) {
    const std::int64_t t_ns = clock.stamp_ns(t);
    truth.advance_to(static_cast<double>(t) * 1e-9);
    const TruthSample ts = truth.sample();

    if (clock.imu_due(t)) {
      if (!push(SensorRecord::of(truth_record(t_ns, ts.q_nb, ts.p_ned_m, ts.v_ned_m_s, ts.moving, id)))) {
        return Status::ok();
      }
      Eigen::Vector3d vib_accel = Eigen::Vector3d::Zero(), vib_gyro = Eigen::Vector3d::Zero();
      if (fx.vibrating) motors.vibration(1.0, imu_dt_s, vibration_rng, vib_accel, vib_gyro);
      const ImuSample imu = imu_record(t_ns, clock.imu_index(), id, ts.gyro_rad_s + vib_gyro,
                                       ts.accel_m_s2 + vib_accel, imu_dt_s, gyro, gyro_rng, accel, accel_rng);
      if (!push(SensorRecord::of(imu))) return Status::ok();
      clock.imu_done();
    }
    if (clock.mag_due(t)) {
      Eigen::Vector3d field_b_uT = ts.mag_uT;
      if (!fx.magnet_passes_s.empty()) {
        field_b_uT += ts.q_nb.conjugate() * fx.magnet_ned_uT(static_cast<double>(t) * 1e-9);
      }
      const Eigen::Vector3d raw = soft_iron_distortion * field_b_uT + s.mag_hard_iron_uT;
      if (!push(SensorRecord::of(mag_record(t_ns, clock.mag_index(), id, raw, mag_dt_s, mag, mag_rng)))) {
        return Status::ok();
      }
      clock.mag_done();
    }
    if (clock.gps_due(t)) {
      GnssFix f{};
      const bool sent = !in_window(fx.gps_outages_s, static_cast<double>(t) * 1e-9);
      if (sent) f = gps.fix(ts.p_ned_m, ts.v_ned_m_s, clock.since_last_fix_s(t), gps_rng);
      if (!gnss_epoch(ctx, nmea, clock, sent ? &f : nullptr, t, t_ns)) return Status::ok();
    }
  }
  return Status::ok();
}

}  // namespace insd::sim
