#include "insd/sim/sim_source.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "insd/navmath/angles.hpp"
#include "insd/nmea/fix_assembler.hpp"
#include "insd/sim/nmea_writer.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/sim/sim_options.hpp"
#include "insd/sim/truth_model.hpp"
#include "insd/sim/utc.hpp"
#include "option_reader.hpp"

namespace insd::sim {

namespace {

constexpr double kStandardGravity_m_s2 = 9.80665;  // the datasheets' "g"

Status parse_course(const toml::node* node, std::vector<Segment>& out) {
  const toml::array* segments = node != nullptr ? node->as_array() : nullptr;
  if (segments == nullptr) return Status::error("course: expected an array of segment tables");
  out.clear();
  for (std::size_t i = 0; i < segments->size(); ++i) {
    const std::string where = "course[" + std::to_string(i) + "]: ";
    const toml::table* t = segments->get(i)->as_table();
    if (t == nullptr) return Status::error(where + "expected a table");
    Segment s;
    const std::string kind = (*t)["kind"].value_or(std::string{});
    if (kind == "straight") s.kind = SegmentKind::kStraight;
    else if (kind == "turn") s.kind = SegmentKind::kTurn;
    else if (kind == "slope") s.kind = SegmentKind::kSlope;
    else if (kind == "stop") s.kind = SegmentKind::kStop;
    else return Status::error(where + "kind must be straight, turn, slope or stop, not \"" + kind + "\"");
    s.duration_s = as_number(t->get("duration_s"));
    if (!(s.duration_s > 0.0)) return Status::error(where + "needs a positive duration_s");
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
    out.push_back(s);
  }
  return Status::ok();
}

// An independent, reproducible random stream per sensor, so changing one sensor's rate or
// options leaves the others' noise unchanged.
std::mt19937_64 stream(std::uint64_t seed, std::uint64_t which) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(which)};
  return std::mt19937_64(seq);
}

// Time of the k-th sample of a stream at rate_hz from t0_ns, without accumulated rounding.
std::int64_t sample_time_ns(std::int64_t t0_ns, std::uint64_t k, double rate_hz) {
  return t0_ns + std::llround(static_cast<double>(k) * 1e9 / rate_hz);
}

void sleep_until(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

Vec3 to_arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

Status SimSource::configure(const PluginConfig& config) {
  const OptionReader o(config.options, kSimOptions, std::size(kSimOptions));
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
  s.seed = static_cast<std::uint64_t>(o.integer("seed"));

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
  s.declination_rad = o.has("declination_deg")
                          ? navmath::deg_to_rad(o.number("declination_deg"))
                          : std::atan2(s.field_ned_uT.y(), s.field_ned_uT.x());
  const std::string utc_text = o.string("start_utc");
  const std::optional<std::int64_t> utc = parse_utc_ns(utc_text);
  if (!utc) return Status::error("start_utc: \"" + utc_text + "\" is not YYYY-MM-DDTHH:MM:SSZ");
  s.start_utc_ns = *utc;

  s.imu_rate_hz = o.number("imu_rate_hz");
  s.mag_rate_hz = o.number("mag_rate_hz");
  s.gps_rate_hz = o.number("gps_rate_hz");
  s.mag_enabled = o.boolean("mag_enabled");
  s.gps_enabled = o.boolean("gps_enabled");
  s.gps_via_nmea = o.boolean("gps_via_nmea");
  s.gps_first_fix_s = o.number("gps_first_fix_s");
  if (!(s.imu_rate_hz > 0.0) || !(s.mag_rate_hz > 0.0) || !(s.gps_rate_hz > 0.0)) {
    return Status::error("imu_rate_hz, mag_rate_hz and gps_rate_hz must be positive");
  }

  const bool ideal = o.boolean("ideal_sensors");
  const double keep = ideal ? 0.0 : 1.0;
  const double deg = navmath::kDegToRad;
  s.gyro.noise_std = keep * o.number("gyro_noise_density_deg_s_rthz") * deg * std::sqrt(s.imu_rate_hz);
  s.gyro.bias_sigma = keep * o.number("gyro_bias_sigma_deg_s") * deg;
  s.gyro.bias_rw = keep * o.number("gyro_bias_rw_deg_s_rts") * deg;
  s.gyro.scale_sigma = keep * o.number("gyro_scale_sigma");
  s.gyro.lsb = keep * o.number("gyro_lsb_deg_s") * deg;
  s.gyro.range = o.number("gyro_range_deg_s") * deg;

  const double ug = 1e-6 * kStandardGravity_m_s2, mg = 1e-3 * kStandardGravity_m_s2;
  s.accel.noise_std = keep * o.number("accel_noise_density_ug_rthz") * ug * std::sqrt(s.imu_rate_hz);
  s.accel.bias_sigma = keep * o.number("accel_bias_sigma_mg") * mg;
  s.accel.bias_rw = keep * o.number("accel_bias_rw_ug_rts") * ug;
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
  site.vehicle = VehicleKind::kGround;  // the simulated robot drives on wheels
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

Status SimSource::run(SourceContext& ctx) {
  const SimSettings& s = settings_;
  const navmath::wgs84::Geodetic origin{navmath::deg_to_rad(s.origin_lat_deg),
                                        navmath::deg_to_rad(s.origin_lon_deg), s.origin_alt_m};
  TruthModel truth(&course_, origin, s.initial_heading_rad, s.field_ned_uT);

  std::mt19937_64 gyro_rng = stream(s.seed, 1), accel_rng = stream(s.seed, 2),
                  mag_rng = stream(s.seed, 3), gps_rng = stream(s.seed, 4);
  TriadErrorModel gyro(s.gyro, gyro_rng), accel(s.accel, accel_rng), mag(s.mag, mag_rng);
  GpsModel gps(s.gps, origin, gps_rng);
  const Eigen::Matrix3d soft_iron_distortion = s.mag_soft_iron.inverse();
  nmea::FixAssembler::Options nmea_options;
  nmea_options.source_id = ctx.source_id();
  nmea_options.rollover_pivot_utc_ns = 0;  // simulated dates are real dates: never roll them over
  nmea::FixAssembler assembler(nmea_options);
  char sentence[kNmeaMaxLen];

  const std::uint16_t id = ctx.source_id();
  const std::int64_t end_ns = end_time_ns();
  const std::int64_t gps_t0_ns = std::llround(s.gps_first_fix_s * 1e9);
  constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  // Real time: start one IMU period from now, so the first record is not already late.
  const std::int64_t base_ns =
      s.max_speed ? kLockstepBase_ns : ctx.now_ns() + std::llround(1e9 / s.imu_rate_hz);

  std::uint64_t k_imu = 0, k_mag = 0, k_gps = 0;
  std::int64_t next_imu = 0, next_mag = s.mag_enabled ? 0 : kNever,
               next_gps = s.gps_enabled ? gps_t0_ns : kNever;
  std::int64_t last_gps = gps_t0_ns;
  const double imu_dt_s = 1.0 / s.imu_rate_hz, mag_dt_s = 1.0 / s.mag_rate_hz;

  // Lockstep: push() returns false only when the service stops, so the run ends there.
  // Real time: false means the ring was full and the runtime counted the drop; carry on.
  auto push = [&](const SensorRecord& r) { return ctx.push(r) || !ctx.lockstep(); };

  while (!ctx.stop_requested()) {
    const std::int64_t t = std::min({next_imu, next_mag, next_gps});
    if (t >= end_ns) break;
    if (!s.max_speed) {
      const double release = static_cast<double>(t) / s.speed;
      sleep_until(base_ns + std::llround(release));
      if (ctx.stop_requested()) break;
    }
    const std::int64_t t_ns = base_ns + t;
    truth.advance_to(static_cast<double>(t) * 1e-9);
    const TruthSample ts = truth.sample();

    if (t == next_imu) {
      Truth tr;
      tr.t_ns = t_ns;
      tr.q_nb = navmath::to_array(ts.q_nb);
      tr.p_ned_m = to_arr(ts.p_ned_m);
      tr.v_ned_m_s = to_arr(ts.v_ned_m_s);
      tr.flags = kTruthHasAttitude | kTruthHasPosition | kTruthHasVelocity |
                 (ts.moving ? kTruthMoving : 0);
      tr.source_id = id;
      if (!push(SensorRecord::of(tr))) return Status::ok();

      ImuSample imu;
      imu.t_ns = t_ns;
      bool gyro_sat = false, accel_sat = false;
      imu.gyro_rad_s = to_arr(gyro.apply(ts.gyro_rad_s, imu_dt_s, gyro_rng, gyro_sat));
      imu.accel_m_s2 = to_arr(accel.apply(ts.accel_m_s2, imu_dt_s, accel_rng, accel_sat));
      imu.counter = static_cast<std::uint32_t>(k_imu);
      imu.source_id = id;
      imu.flags = static_cast<std::uint16_t>(kImuGyroValid | kImuAccelValid |
                                             (gyro_sat ? kImuGyroSaturated : 0) |
                                             (accel_sat ? kImuAccelSaturated : 0));
      if (!push(SensorRecord::of(imu))) return Status::ok();
      next_imu = sample_time_ns(0, ++k_imu, s.imu_rate_hz);
    }
    if (t == next_mag) {
      MagSample m;
      m.t_ns = t_ns;
      bool sat = false;
      const Eigen::Vector3d raw = soft_iron_distortion * ts.mag_uT + s.mag_hard_iron_uT;
      m.mag_uT = to_arr(mag.apply(raw, mag_dt_s, mag_rng, sat));
      m.counter = static_cast<std::uint32_t>(k_mag);
      m.source_id = id;
      m.flags = static_cast<std::uint16_t>(kMagValid | (sat ? kMagSaturated : 0));
      if (!push(SensorRecord::of(m))) return Status::ok();
      next_mag = sample_time_ns(0, ++k_mag, s.mag_rate_hz);
    }
    if (t == next_gps) {
      GnssFix f = gps.fix(ts.p_ned_m, ts.v_ned_m_s, static_cast<double>(t - last_gps) * 1e-9, gps_rng);
      f.t_ns = t_ns;
      f.utc_ns = s.start_utc_ns + t;
      f.source_id = id;
      bool have_fix = true;
      if (s.gps_via_nmea) {
        // Through the real parser: what reaches the estimator is what a receiver's text gives.
        const NmeaEpoch epoch{f.utc_ns, f.lat_deg, f.lon_deg, f.alt_msl_m,
                              s.gps.geoid_separation_m, f.speed_m_s, f.course_deg, f.hdop,
                              f.satellites};
        std::optional<GnssFix> decoded;
        for (auto* format : {&format_gga, &format_rmc}) {
          const std::size_t n = format(epoch, sentence);
          if (auto out = assembler.feed(std::string_view(sentence, n), t_ns)) decoded = out;
        }
        if (auto out = assembler.poll(t_ns, true)) decoded = out;  // the epoch is complete
        if (decoded) {
          f = *decoded;
        } else {
          ctx.count_malformed();  // our own sentences refused: a bug, counted, never pushed
        }
        have_fix = decoded.has_value();
      }
      if (have_fix && !push(SensorRecord::of(f))) return Status::ok();
      last_gps = t;
      next_gps = sample_time_ns(gps_t0_ns, ++k_gps, s.gps_rate_hz);
    }
  }
  return Status::ok();
}

}  // namespace insd::sim
