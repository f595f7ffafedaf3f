// The sim source's multirotor (vehicle = "multirotor"): its options and its run loop.
//
// Per IMU instant: the wind's gust process steps to it, the truth (multirotor_truth.hpp) gives the
// rigid-body readings, the rotors add their vibration (rotor_effects.hpp), and the IMU's own
// errors (sensor_errors.hpp) come last, as in the chip. The magnetometer reads the Earth's field
// through the vehicle's soft/hard iron plus the motors' field. GNSS: the robot's Gauss-Markov
// receiver error (gps_model.hpp) plus white noise, no fix inside an outage window. The barometer
// (baro_model.hpp) reads the static pressure at the vehicle's height above sea level, with the
// weather's trend, the rotor wash at its airspeed and the ground effect under it, at IMU instants
// (every baro_every-th one). Records go out in timestamp order, Truth before the IMU sample of the
// same instant, as for the robot.
#include <algorithm>
#include <cmath>
#include <string>

#include "gnss_emitter.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/sim/multirotor_truth.hpp"
#include "insd/sim/sim_options.hpp"
#include "insd/sim/sim_source.hpp"
#include "option_reader.hpp"
#include "run_helpers.hpp"
#include "sample_clock.hpp"

namespace insd::sim {

namespace {

constexpr KindName<FlightKind> kFlightKinds[] = {{"takeoff", FlightKind::kTakeoff}, {"hover", FlightKind::kHover},
                                                 {"yaw", FlightKind::kYaw},         {"leg", FlightKind::kLeg},
                                                 {"land", FlightKind::kLand}};

Status parse_flight(const toml::node* node, std::vector<FlightSegment>& out) {
  return parse_segments(node, "flight", kFlightKinds, out,
                        [](const toml::table& table, const std::string& where, FlightSegment& s) {
    const toml::table* t = &table;
    auto optional = [&](const char* key) {
      return t->contains(key) ? as_number(t->get(key)) : 0.0;
    };
    s.height_m = optional("height_m");
    s.yaw_rad = navmath::deg_to_rad(optional("yaw_deg"));
    s.forward_m_s = optional("forward_m_s");
    s.right_m_s = optional("right_m_s");
    s.climb_m = optional("climb_m");
    s.yaw_rate_rad_s = navmath::deg_to_rad(optional("yaw_rate_deg_s"));
    if (s.kind == FlightKind::kTakeoff && !(s.height_m > 0.0)) {
      return Status::error(where + "a takeoff needs height_m > 0");
    }
    if (s.kind == FlightKind::kYaw && !t->contains("yaw_deg")) return Status::error(where + "a yaw spin needs yaw_deg");
    for (double v : {s.height_m, s.yaw_rad, s.forward_m_s, s.right_m_s, s.climb_m, s.yaw_rate_rad_s}) {
      if (!std::isfinite(v)) return Status::error(where + "a value is not a number");
    }
    return Status::ok();
  });
}

}  // namespace

Status SimSource::configure_multirotor(const OptionReader& o, double keep, MultirotorSettings& uav,
                                       FlightPlan& plan) {
  if (Status st = parse_flight(o.node("flight"), uav.segments); !st) return st;
  std::string error;
  if (!plan.build(uav.segments, o.number("max_accel_m_s2"), o.number("ramp_s"), error)) {
    return Status::error("flight: " + error);
  }
  uav.drag_1_s = o.number("drag_coefficient_1_s");
  uav.wind.mean_ned_m_s = o.vec3("wind_ned_m_s");
  uav.wind.gust_sigma_m_s = o.vec3("gust_sigma_m_s");
  uav.wind.gust_time_s = o.number("gust_time_s");
  uav.wind.ground_layer_m = o.number("wind_ground_layer_m");
  // Vibration and the motor field belong to the vehicle, not to the sensor: ideal_sensors keeps them.
  uav.rotor = read_rotor_effects(o);
  uav.gps_white_m = keep * o.number("gps_white_noise_m");
  uav.gps_alt_white_m = keep * o.number("gps_alt_white_noise_m");
  uav.baro_rate_hz = o.number("baro_rate_hz");
  uav.baro.noise_pa = o.number("baro_noise_pa");
  uav.baro.weather_sigma_pa_h = o.number("baro_weather_sigma_pa_h");
  uav.baro.wash_coef = o.vec3("baro_wash_coef");
  uav.baro.ground_pa = o.number("baro_ground_pa");
  if (Status st = parse_windows(o.node("gps_outages"), "gps_outages", uav.gps_outages_s); !st) return st;
  for (const Eigen::Vector3d& v : {uav.wind.mean_ned_m_s, uav.wind.gust_sigma_m_s, uav.rotor.accel_sine_rms_m_s2,
                                   uav.rotor.gyro_sine_rms_rad_s, uav.rotor.motor_field_uT,
                                   uav.baro.wash_coef}) {
    if (!v.allFinite()) return Status::error("a multirotor vector option needs 3 numbers");
  }
  return Status::ok();
}

Status SimSource::run_multirotor(SourceContext& ctx) {
  const SimSettings& s = settings_;
  const MultirotorSettings& u = s.uav;
  const navmath::wgs84::Geodetic origin{navmath::deg_to_rad(s.origin_lat_deg),
                                        navmath::deg_to_rad(s.origin_lon_deg), s.origin_alt_m};
  MultirotorTruth truth(&flight_, origin, s.initial_heading_rad, u.drag_1_s, s.field_ned_uT);

  // Streams 1-4 as the robot's; the multirotor's own effects have their own.
  std::mt19937_64 gyro_rng = stream(s.random_seed, 1), accel_rng = stream(s.random_seed, 2),
                  mag_rng = stream(s.random_seed, 3), gps_rng = stream(s.random_seed, 4),
                  vibration_rng = stream(s.random_seed, 5), wind_rng = stream(s.random_seed, 6),
                  gps_white_rng = stream(s.random_seed, 7), baro_rng = stream(s.random_seed, 8);
  TriadErrorModel gyro(s.gyro, gyro_rng), accel(s.accel, accel_rng), mag(s.mag, mag_rng);
  GpsModel gps(s.gps, origin, gps_rng);
  RotorEffects rotors(u.rotor, vibration_rng);
  WindModel wind(u.wind, wind_rng);
  BaroModel baro(u.baro, baro_rng);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::Matrix3d soft_iron_distortion = s.mag_soft_iron.inverse();
  NmeaRoundTrip nmea(ctx.source_id());

  const std::uint16_t id = ctx.source_id();
  const double imu_dt_s = 1.0 / s.imu_rate_hz, mag_dt_s = 1.0 / s.mag_rate_hz;
  const std::uint64_t baro_every =
      u.baro_rate_hz > 0.0
          ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(s.imu_rate_hz / u.baro_rate_hz)))
          : 0;
  const double baro_dt_s = static_cast<double>(baro_every) * imu_dt_s;
  const double origin_msl_m = s.origin_alt_m - s.gps.geoid_separation_m;
  SampleClock clock(s, end_time_ns(), ctx);
  auto push = [&](const SensorRecord& r) { return ctx.push(r) || !ctx.lockstep(); };

  std::int64_t t = 0, last_t = 0;
  while (clock.next(ctx, t)) {
    const std::int64_t t_ns = clock.stamp_ns(t);
    const double t_s = static_cast<double>(t) * 1e-9;
    wind.step(static_cast<double>(t - last_t) * 1e-9, wind_rng);
    last_t = t;
    truth.advance_to(t_s);
    const MultirotorSample ts = truth.sample(wind);

    if (clock.imu_due(t)) {
      if (!push(SensorRecord::of(truth_record(t_ns, ts.q_nb, ts.p_ned_m, ts.v_ned_m_s, ts.moving, id)))) {
        return Status::ok();
      }
      Eigen::Vector3d vib_accel, vib_gyro;
      rotors.vibration(ts.thrust_ratio, imu_dt_s, vibration_rng, vib_accel, vib_gyro);
      const ImuSample imu = imu_record(t_ns, clock.imu_index(), id, ts.gyro_rad_s + vib_gyro,
                                       ts.accel_m_s2 + vib_accel, imu_dt_s, gyro, gyro_rng, accel, accel_rng);
      if (!push(SensorRecord::of(imu))) return Status::ok();
      if (baro_every != 0 && clock.imu_index() % baro_every == 0) {
        BaroInputs in;
        in.height_msl_m = origin_msl_m - ts.p_ned_m.z();
        in.height_agl_m = ts.height_agl_m;
        in.air_velocity_body_m_s = ts.r_nb.transpose() * (ts.v_ned_m_s - ts.wind_ned_m_s);
        in.thrust_ratio = ts.thrust_ratio;
        const BaroReading r = baro.read(in, baro_dt_s, baro_rng);
        BaroSample b;
        b.t_ns = t_ns;
        b.pressure_pa = r.pressure_pa;
        b.temperature_degc = r.temperature_c;
        b.counter = static_cast<std::uint32_t>(clock.imu_index() / baro_every);
        b.source_id = id;
        if (!push(SensorRecord::of(b))) return Status::ok();
      }
      clock.imu_done();
    }
    if (clock.mag_due(t)) {
      const Eigen::Vector3d raw =
          soft_iron_distortion * ts.mag_uT + s.mag_hard_iron_uT + rotors.motor_field_uT(ts.thrust_ratio);
      if (!push(SensorRecord::of(mag_record(t_ns, clock.mag_index(), id, raw, mag_dt_s, mag, mag_rng)))) {
        return Status::ok();
      }
      clock.mag_done();
    }
    if (clock.gps_due(t)) {
      GnssFix f{};
      const bool sent = !u.in_outage(t_s);
      if (sent) {
        const Eigen::Vector3d white{u.gps_white_m * unit(gps_white_rng), u.gps_white_m * unit(gps_white_rng),
                                    u.gps_alt_white_m * unit(gps_white_rng)};
        f = gps.fix(ts.p_ned_m + white, ts.v_ned_m_s, clock.since_last_fix_s(t), gps_rng);
      }
      if (!gnss_epoch(ctx, nmea, clock, sent ? &f : nullptr, t, t_ns)) return Status::ok();
    }
  }
  return Status::ok();
}

}  // namespace insd::sim
