// The sim's sample schedule and record stamping, shared by both vehicles' run loops. Private to
// the sim plugin.
//
// Every stream has its own rate; sample k of a stream is at t0 + k / rate (no accumulated
// rounding). At a numeric `speed` each instant is released with clock_nanosleep(TIMER_ABSTIME)
// at base + t / speed; at "max" records are stamped from kLockstepBase_ns and pushed at once.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/navmath/rotation.hpp"
#include "insd/plugin.hpp"
#include "insd/sim/sim_source.hpp"
#include "insd/time.hpp"
#include "run_helpers.hpp"

namespace insd::sim {

class SampleClock {
 public:
  SampleClock(const SimSettings& s, std::int64_t end_ns, SourceContext& ctx)
      : s_(s),
        end_ns_(end_ns),
        gps_t0_ns_(std::llround(s.gps_first_fix_s * 1e9)),
        // Real time: start one IMU period from now, so the first record is not already late.
        base_ns_(s.max_speed ? SimSource::kLockstepBase_ns : ctx.now_ns() + std::llround(1e9 / s.imu_rate_hz)),
        next_mag_(s.mag_enabled ? 0 : kNever),
        next_gps_(s.gps_enabled ? gps_t0_ns_ : kNever),
        last_gps_(gps_t0_ns_) {}

  // The next instant (simulated ns since the start); false when the run is over (the end time,
  // or a stop requested while waiting for it in real time).
  bool next(SourceContext& ctx, std::int64_t& t) {
    if (ctx.stop_requested()) return false;
    t = std::min({next_imu_, next_mag_, next_gps_});
    if (t >= end_ns_) return false;
    if (!s_.max_speed) {
      const double release = static_cast<double>(t) / s_.speed;
      sleep_until_monotonic_ns(base_ns_ + std::llround(release));
      if (ctx.stop_requested()) return false;
    }
    return true;
  }
  std::int64_t stamp_ns(std::int64_t t) const { return base_ns_ + t; }

  bool imu_due(std::int64_t t) const { return t == next_imu_; }
  bool mag_due(std::int64_t t) const { return t == next_mag_; }
  bool gps_due(std::int64_t t) const { return t == next_gps_; }
  std::uint64_t imu_index() const { return k_imu_; }
  std::uint64_t mag_index() const { return k_mag_; }
  // Simulated time since the last fix sent (s), for the receiver's error process.
  double since_last_fix_s(std::int64_t t) const { return static_cast<double>(t - last_gps_) * 1e-9; }

  void imu_done() { next_imu_ = sample_time_ns(0, ++k_imu_, s_.imu_rate_hz); }
  void mag_done() { next_mag_ = sample_time_ns(0, ++k_mag_, s_.mag_rate_hz); }
  // sent: a fix went out at t (false: an outage skipped this epoch).
  void gps_done(std::int64_t t, bool sent) {
    if (sent) last_gps_ = t;
    next_gps_ = sample_time_ns(gps_t0_ns_, ++k_gps_, s_.gps_rate_hz);
  }

 private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  const SimSettings& s_;
  std::int64_t end_ns_, gps_t0_ns_, base_ns_;
  std::uint64_t k_imu_ = 0, k_mag_ = 0, k_gps_ = 0;
  std::int64_t next_imu_ = 0, next_mag_, next_gps_, last_gps_;
};

inline Truth truth_record(std::int64_t t_ns, const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& p_ned_m,
                          const Eigen::Vector3d& v_ned_m_s, bool moving, std::uint16_t id) {
  Truth tr;
  tr.t_ns = t_ns;
  tr.q_nb = navmath::to_array(q_nb);
  tr.p_ned_m = to_arr(p_ned_m);
  tr.v_ned_m_s = to_arr(v_ned_m_s);
  tr.flags = kTruthHasAttitude | kTruthHasPosition | kTruthHasVelocity | (moving ? kTruthMoving : 0);
  tr.source_id = id;
  return tr;
}

// The IMU sample of ideal readings through the chip's errors.
inline ImuSample imu_record(std::int64_t t_ns, std::uint64_t k, std::uint16_t id, const Eigen::Vector3d& gyro_rad_s,
                            const Eigen::Vector3d& accel_m_s2, double dt_s, TriadErrorModel& gyro,
                            std::mt19937_64& gyro_rng, TriadErrorModel& accel, std::mt19937_64& accel_rng) {
  ImuSample imu;
  imu.t_ns = t_ns;
  bool gyro_sat = false, accel_sat = false;
  imu.gyro_rad_s = to_arr(gyro.apply(gyro_rad_s, dt_s, gyro_rng, gyro_sat));
  imu.accel_m_s2 = to_arr(accel.apply(accel_m_s2, dt_s, accel_rng, accel_sat));
  imu.counter = static_cast<std::uint32_t>(k);
  imu.source_id = id;
  imu.flags = static_cast<std::uint16_t>(kImuGyroValid | kImuAccelValid | (gyro_sat ? kImuGyroSaturated : 0) |
                                         (accel_sat ? kImuAccelSaturated : 0));
  return imu;
}

inline MagSample mag_record(std::int64_t t_ns, std::uint64_t k, std::uint16_t id, const Eigen::Vector3d& raw_uT,
                            double dt_s, TriadErrorModel& mag, std::mt19937_64& mag_rng) {
  MagSample m;
  m.t_ns = t_ns;
  bool sat = false;
  m.mag_uT = to_arr(mag.apply(raw_uT, dt_s, mag_rng, sat));
  m.counter = static_cast<std::uint32_t>(k);
  m.source_id = id;
  m.flags = static_cast<std::uint16_t>(kMagValid | (sat ? kMagSaturated : 0));
  return m;
}

}  // namespace insd::sim
