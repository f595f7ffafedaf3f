// The "sim" source: a simulated six-wheeled ground robot (the seed paper's test platform) driving
// a looped course, with its IMU (ITG-3200 + ADXL345, 100 Hz), magnetometer (LSM303DLM) and GPS
// (LS20031, 5 Hz), plus a Truth record for every IMU sample so sinks can score estimators live.
// With vehicle = "multirotor" it flies a quadcopter's flight plan instead (multirotor_truth.hpp,
// multirotor_source.cpp), with its rotors' vibration and field and a wandering GNSS error.
//
// run() pushes records in timestamp order; at one instant Truth comes first, then IMU, mag, GNSS
// (so a sink holds the truth of a sample before any estimate that includes it).
// Time: at a numeric `speed` records are released with clock_nanosleep(TIMER_ABSTIME) on
// CLOCK_MONOTONIC and stamped start + simulated time (= release time at speed 1); at "max" they
// are pushed as fast as the runtime takes them, stamped 1 s + simulated time, and the source says
// as_fast_as_possible() so the runtime runs in lockstep.
// All models are rebuilt at the start of run() from `random_seed`, so every run of the same config
// produces the same records; nothing allocates per sample.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "insd/plugin.hpp"
#include "insd/sim/course.hpp"
#include "insd/sim/flight_plan.hpp"
#include "insd/sim/gps_model.hpp"
#include "insd/sim/multirotor_settings.hpp"
#include "insd/sim/robot_effects.hpp"
#include "insd/sim/sensor_errors.hpp"

namespace insd::sim {

struct SimSettings {
  bool max_speed = false;
  double speed = 1.0;
  double duration_s = 0.0;          // as configured (0 = see end_time_ns())
  std::uint64_t random_seed = 1;
  std::vector<Segment> segments;
  double max_accel_m_s2 = 0.5, ramp_s = 1.0;
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0, origin_alt_m = 0.0;
  double initial_heading_rad = 0.0;
  Eigen::Vector3d field_ned_uT = Eigen::Vector3d::Zero();
  double declination_rad = 0.0;
  std::int64_t start_utc_ns = 0;
  double imu_rate_hz = 100.0, mag_rate_hz = 100.0, gps_rate_hz = 5.0;
  bool mag_enabled = true, gps_enabled = true, gps_via_nmea = false;
  double gps_first_fix_s = 0.0;
  TriadErrorParams gyro{}, accel{}, mag{};  // per-sample noise std already derived
  Eigen::Vector3d mag_hard_iron_uT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mag_soft_iron = Eigen::Matrix3d::Identity();  // calibration matrix S
  GpsParams gps{};
  RobotEffectSettings robot{};  // the robot's vibration, GNSS outages, magnet passes
  bool multirotor = false;  // vehicle = "multirotor": fly `flight` instead of driving `course`
  MultirotorSettings uav{};
  std::string imu_model;    // the chip the IMU imitates (a noise preset's name), told in the site
};

class OptionReader;
class NmeaRoundTrip;
class SampleClock;

class SimSource final : public Source {
 public:
  Status configure(const PluginConfig& config) override;
  bool as_fast_as_possible() const override { return settings_.max_speed; }
  SiteInfo site_info() const override;
  Status run(SourceContext& ctx) override;

  const SimSettings& settings() const { return settings_; }
  // Simulated time at which run() finishes (INT64_MAX = never).
  std::int64_t end_time_ns() const;

  // Simulated time 0 in lockstep mode (a fixed, positive base keeps t_ns clear of "unset").
  static constexpr std::int64_t kLockstepBase_ns = 1'000'000'000;
  static constexpr double kDefaultMaxDuration_s = 300.0;

 private:
  // multirotor_source.cpp: the multirotor's options and run loop.
  static Status configure_multirotor(const OptionReader& o, double keep, MultirotorSettings& uav,
                                     FlightPlan& plan);
  Status run_multirotor(SourceContext& ctx);
  // The GNSS epoch due at simulated time t (both vehicles): the fix (nullptr inside an outage) is
  // stamped, passed through NMEA when configured and pushed; without one only the watermark moves
  // on. False when the run must end (lockstep stopping).
  bool gnss_epoch(SourceContext& ctx, NmeaRoundTrip& nmea, SampleClock& clock, GnssFix* fix, std::int64_t t,
                  std::int64_t t_ns) const;

  SimSettings settings_{};
  Course course_{};
  FlightPlan flight_{};
};

}  // namespace insd::sim
