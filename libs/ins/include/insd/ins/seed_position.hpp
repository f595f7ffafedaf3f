// position_model = "seed": the seed paper's displacement method (section 2.2), faithfully.
//
//   1. Attitude from a small filter inside (the seed's own structure): gyro integration, roll and
//      pitch pulled towards the accelerometer's leveling, heading towards the tilt-compensated
//      magnetometer (eq. 7-9) when there is one. Without a magnetometer the heading starts from
//      the first GNSS course above align_speed_m_s and then follows the gyro. The gyro bias is
//      taken as the mean rate during rest (the seed's "previous calibration").
//   2. Gravity and rotation removed in the body frame, eq. (11)-(15), written for an FRD specific
//      force (reads -g on z at rest, where the seed's sensor reads +g): a_Ib = f_b + g_b - w x v_b.
//   3. High-pass filter on the acceleration, integrate to velocity, high-pass filter the
//      velocity.
//   4. Velocity sign correction. The seed says the filtered velocity "changes sign at random",
//      corrupting the displacement, and corrects it by sampling the velocity. Interpreted as: the
//      high-pass filters make every velocity pulse undershoot and ring through zero after the
//      motion stops. Per body axis, the sign the velocity takes when it first leaves a deadband is
//      latched as the direction of travel; samples of the opposite sign are the filter's
//      undershoot and are set to zero; the latch is released once the IMU is at rest and the velocity
//      back inside the deadband.
//   5. Integrate the corrected body velocity, rotated to NED, into a displacement and add it to
//      the first GNSS fix (the origin) to give latitude/longitude. Option reanchor_on_fix adds it
//      to the latest fix instead (not in the paper; it makes GNSS-outage comparisons meaningful).
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <toml++/toml.h>

#include "insd/ins/high_pass.hpp"
#include "insd/ins/rest_config.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::ins {

struct SeedParams {
  SeedParams();  // the declared defaults (seed_position.cpp's kSeedOptions): written once, there
  double accel_highpass_hz;
  double velocity_highpass_hz;
  double sign_deadband_m_s;
  double tilt_gain;     // 1/s: pull of roll/pitch towards the accelerometer
  double heading_gain;  // 1/s: pull of heading towards the magnetometer
  double align_speed_m_s;
  double rest_window_s;
  double rest_gyro_std_rad_s;
  double rest_accel_std_m_s2;
  double declination_deg;  // NaN: the site's
  bool reanchor_on_fix;
};

insd::OptionTable seed_options();
insd::Status load_seed_params(const toml::table& t, SeedParams& p);

class SeedPosition final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig& config) override;
  void configure(const SeedParams& params, const insd::SiteInfo& site);
  void on_imu(const insd::ImuSample& sample) override;
  void on_mag(const insd::MagSample& sample) override;
  void on_gnss(const insd::GnssFix& fix) override;
  void output(insd::NavState& out) const override;
  void reinitialise(const insd::NavState& from) override;

  // Displacement (NED, m) since the anchor fix; velocity after sign correction (body).
  const Eigen::Vector3d& displacement_ned_m() const { return disp_n_; }
  const Eigen::Vector3d& velocity_body_m_s() const { return v_corr_b_; }
  const Eigen::Vector3d& velocity_highpassed_body_m_s() const { return hp_vel_.value(); }

 private:
  void reset();
  void attitude_step(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt);

  SeedParams params_{};
  insd::SiteInfo site_{};
  double declination_rad_ = 0.0;
  navmath::RestDetector rest_{};
  HighPass3 hp_accel_{};
  HighPass3 hp_vel_{};

  bool have_imu_ = false;
  std::int64_t t_ns_ = 0;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_b_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nb_ = Eigen::Quaterniond::Identity();
  bool attitude_init_ = false;
  bool heading_init_ = false;
  bool mag_seen_ = false;
  bool heading_from_course_ = false;  // NavState::alignment: what gave the heading
  bool handed_over_ = false;
  Eigen::Vector3d mag_b_ = Eigen::Vector3d::Zero();

  Eigen::Vector3d v_int_b_ = Eigen::Vector3d::Zero();   // integral of the filtered acceleration
  Eigen::Vector3d v_corr_b_ = Eigen::Vector3d::Zero();  // after high-pass and sign correction
  Eigen::Vector3i sign_latch_ = Eigen::Vector3i::Zero();
  Eigen::Vector3d disp_n_ = Eigen::Vector3d::Zero();

  bool anchored_ = false;
  navmath::wgs84::Geodetic anchor_{};
  bool origin_set_ = false;
  navmath::wgs84::Geodetic origin_{};
  double g_m_s2_ = 9.80665;
};

}  // namespace insd::ins
