// Everything the INS/GNSS filter learns while it runs, in one value: a reset is `state = {}`
// (then the filter re-applies what is configured, such as a fixed origin). What is configured
// (InsParams, the site) and what is not filter state (the UTC mapping, counters of dropped
// samples: the adapter's, ins_estimator.hpp) lives outside it and survives a reset.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "insd/ins/baro_updates.hpp"
#include "insd/ins/drag_fusion.hpp"
#include "insd/ins/error_state_filter.hpp"
#include "insd/ins/alignment.hpp"
#include "insd/ins/gnss_rejection_policy.hpp"
#include "insd/ins/gravity_averager.hpp"
#include "insd/ins/in_motion_alignment.hpp"
#include "insd/ins/ins_inputs.hpp"
#include "insd/ins/rest_config.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

struct InsState {
  ErrorStateFilter kf{};
  navmath::RestDetector rest{};

  bool biases_warm = false;  // the biases came from an earlier run (warm start: the warm sigmas)
  bool aligned = false;
  bool heading_known = false;
  bool position_known = false;
  bool at_rest = false;
  bool origin_set = false;
  navmath::wgs84::Geodetic origin{};

  // IMU timing and the latest readings.
  bool have_imu = false;
  std::int64_t t_imu_ns = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_n = Eigen::Vector3d::Zero();  // estimated acceleration over ground, NED
  // The gyro less its bias, low-passed over kTurnRateTau_s (ins_filter.cpp): the turn the gyro's
  // scale-factor error acts on (ProcessNoise::turn_rate_b_rad_s), FRD.
  Eigen::Vector3d turn_rate_b_rad_s = Eigen::Vector3d::Zero();

  // Before alignment: the specific force integral and recent fixes for an in-motion alignment.
  InMotionAlignment in_motion{};
  // Before alignment: block means of gravity through vibration.
  GravityAverager gravity{};
  // What levelled the attitude, and what completed the alignment (the heading too): kNone until
  // then. The times (IMU clock) of the first sample, the first fix and the alignment.
  AlignedBy levelled_by = AlignedBy::kNone;
  AlignedBy aligned_by = AlignedBy::kNone;
  std::int64_t t_first_imu_ns = 0;
  std::int64_t t_first_fix_ns = 0;
  std::int64_t t_aligned_ns = 0;
  bool mag_refused = false;  // the averaged field was too disturbed for a heading

  // Magnetometer.
  bool mag_seen = false;
  bool mag_disturbed = false;
  bool mag_rejected = false;
  Eigen::Vector3d mag_mean_b = Eigen::Vector3d::Zero();
  std::int64_t t_mag_update_ns = 0;

  // GNSS.
  GnssInput fix_before_alignment{};  // the newest fix seen before alignment (at rest: still valid)
  bool have_fix_before_alignment = false;
  std::int64_t t_gnss_accept_ns = 0;
  double last_gnss_speed_m_s = std::numeric_limits<double>::quiet_NaN();
  std::int64_t t_gnss_speed_ns = 0;
  Eigen::Vector2d last_gnss_v_ne_m_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d gnss_accel_lp_ne_m_s2 = Eigen::Vector2d::Zero();  // low-passed (kGnssAccelTau_s)
  GnssRejectionPolicy gnss_rejections{};
  bool gnss_rejected = false;

  // Barometer: the samples since the last update, and the offset state's life.
  BaroBlock baro_block{};
  std::int64_t t_baro_update_ns = 0;
  bool baro_offset_known = false;  // kBaroOffset started (its row of P is zero until then)
  bool baro_on_ground = false;     // the last block was not fused: at rest or in ground effect
  bool baro_rejected = false;
  int baro_rejections = 0;         // in a row
  float baro_ratio = std::numeric_limits<float>::quiet_NaN();

  std::int64_t t_rest_update_ns = 0;
  std::int64_t t_nhc_ns = 0;

  // Rotor drag: the accelerometer's window since the last update, and where the vehicle last
  // rested (the ground it takes off from).
  DragWindow drag_window{};
  std::int64_t t_drag_ns = 0;
  bool rest_alt_known = false;
  double rest_alt_m = 0.0;
  bool drag_fused = false;  // the last drag window was fused
  // The accelerometer's white-noise density as the rotors' vibration makes it, measured over the
  // last drag window (0 until one): the velocity random walk the prediction must allow.
  double vibration_noise_m_s2_sqrt_hz = 0.0;
  // A drag window in the air shook the accelerometer beyond kMotorsHeardRestStds times the rest
  // test's spread: this airframe's running motors keep its IMU from any rest, so a quiet IMU means
  // stopped motors, wherever the vehicle is (ins_filter.cpp's rest rules).
  bool motors_heard = false;
  // The specific force a rotorcraft's covariance is linearised about (NED, the reading low-passed).
  Eigen::Vector3d specific_force_lp_n_m_s2 = Eigen::Vector3d::Zero();
  bool specific_force_lp_known = false;
  float drag_ratio = std::numeric_limits<float>::quiet_NaN();
  bool numerical_fault = false;

  float mag_ratio = std::numeric_limits<float>::quiet_NaN();
  float pos_ratio = std::numeric_limits<float>::quiet_NaN();
  float vel_ratio = std::numeric_limits<float>::quiet_NaN();
};

}  // namespace insd::ins
