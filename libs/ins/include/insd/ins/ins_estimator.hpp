// position_model = "ins": strapdown INS on WGS-84 with a 15-state error-state EKF, aided by GNSS
// position and horizontal velocity, zero-velocity/zero-rate updates at rest, a non-holonomic
// constraint and a magnetometer heading.
//
// Life of an estimate:
//   1. Alignment. At rest for align_static_s: roll/pitch from the mean specific force, heading
//      from the magnetometer (else pending until the GNSS course is usable). Moving from the
//      start: once GNSS speed exceeds align_speed_m_s, heading = course and roll/pitch from the
//      specific force with the GNSS-derived acceleration removed.
//   2. Before the first fix: attitude (and velocity at rest) only; position flagged unknown.
//   3. With fixes: full navigation; WGS-84 and NED from the origin (the first fix, or the site's /
//      option's fixed origin).
//   4. GNSS lost: dead reckoning with growing covariance, kHealthDeadReckoning.
// Everything after configure() is allocation-free (fixed-size Eigen), for the real-time thread.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "insd/ins/error_state_filter.hpp"
#include "insd/ins/ins_params.hpp"
#include "insd/ins/rest_detector.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/plugin.hpp"

namespace insd::ins {

class InsEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig& config) override;
  // The same, from code: parameters and site given directly.
  void configure(const InsParams& params, const insd::SiteInfo& site);

  void on_imu(const insd::ImuSample& sample) override;
  void on_mag(const insd::MagSample& sample) override;
  void on_gnss(const insd::GnssFix& fix) override;
  void output(insd::NavState& out) const override;
  void reinitialise(const insd::NavState& from) override;

  // Start from biases learnt in an earlier run (state persistence), before the first sample; the
  // alignment then gives them the seeded (repeatability) sigmas instead of the cold ones.
  void seed_biases(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2) {
    kf_.x.gyro_bias_rad_s = gyro_rad_s;
    kf_.x.accel_bias_m_s2 = accel_m_s2;
    biases_seeded_ = true;
  }

  // Introspection for tests and tools.
  bool aligned() const { return aligned_; }
  bool heading_known() const { return heading_known_; }
  bool position_known() const { return position_known_; }
  bool at_rest() const { return at_rest_; }
  const ErrorStateFilter& filter() const { return kf_; }
  const InsParams& params() const { return params_; }
  std::uint64_t dropped_samples() const { return dropped_; }

 private:
  void reset_state();
  void align(const Eigen::Quaterniond& q_nb, bool heading_known);
  void initialise_covariance();
  void set_heading(double yaw_rad);
  void apply_rest_updates();
  void apply_nhc();
  // 1-sigma position noise of a fix: horizontal from its HDOP, vertical from its VDOP (HDOP
  // times gnss_vdop_per_hdop when the receiver gives none), both times gnss_uere_m.
  struct FixSigmas {
    double h_m = 0.0, v_m = 0.0;
  };
  FixSigmas fix_sigmas(const insd::GnssFix& fix) const;
  // The altitude a fix gives: above the ellipsoid, else above mean sea level with the unknown
  // geoid separation as a variance of its own. That error is the same for every fix of a site,
  // so averaging fixes never reduces it: it is added once, after the average.
  struct FixAltitude {
    bool known = false;  // a 3-D fix with an altitude
    double alt_m = 0.0;
    double geoid_var_m2 = 0.0;
  };
  static FixAltitude fix_altitude(const insd::GnssFix& fix);
  // The antenna's position in a fix; without an altitude, the current estimate's.
  navmath::wgs84::Geodetic antenna_of(const insd::GnssFix& fix, const FixAltitude& alt) const;
  void initialise_position(const insd::GnssFix& fix);
  void set_position(const navmath::wgs84::Geodetic& antenna, double var_h_m2, double var_v_m2);
  bool try_in_motion_alignment(const insd::GnssFix& fix, const Eigen::Vector2d& v_ne);
  void check_numerics();

  InsParams params_{};
  insd::SiteInfo site_{};
  ProcessNoise q_{};
  double declination_rad_ = 0.0;
  Eigen::Vector3d field_ref_n_uT_ = Eigen::Vector3d::Constant(kNaN);

  ErrorStateFilter kf_{};
  RestDetector rest_{};

  bool biases_seeded_ = false;
  bool aligned_ = false;
  bool heading_known_ = false;
  bool position_known_ = false;
  bool at_rest_ = false;
  bool origin_set_ = false;
  navmath::wgs84::Geodetic origin_{};

  // IMU timing and the latest readings.
  bool have_imu_ = false;
  std::int64_t t_imu_ns_ = 0;
  Eigen::Vector3d gyro_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_n_ = Eigen::Vector3d::Zero();  // estimated acceleration over ground
  std::uint64_t dropped_ = 0;

  // Specific force integrated since the start and recent GNSS velocities with the integral's
  // value at their time: the in-motion alignment compares the two over about a second. The fix's
  // antenna position rides along, so the first position can average the fixes before alignment.
  struct VelocityMark {
    std::int64_t t_ns = 0;
    Eigen::Vector2d v_ne = Eigen::Vector2d::Zero();
    Eigen::Vector3d f_integral = Eigen::Vector3d::Zero();
    double f_time_s = 0.0;
    navmath::wgs84::Geodetic antenna{};
    bool has_alt = false;
    double var_h_m2 = 0.0, var_v_m2 = 0.0;  // the fix's own position noise (no geoid term)
  };
  static constexpr int kVelocityMarks = 32;
  // The antenna position of `fix` averaged with the marked fixes of the last second, each moved
  // forward by the GNSS velocity (trapezoid: exact under constant acceleration); the variances
  // are those of the average.
  struct AveragedFix {
    navmath::wgs84::Geodetic antenna{};
    double var_h_m2 = 0.0, var_v_m2 = 0.0;
  };
  AveragedFix average_recent_fixes(const insd::GnssFix& fix, const navmath::wgs84::Geodetic& ant,
                                   const FixAltitude& alt, const Eigen::Vector2d& v_ne) const;
  std::array<VelocityMark, kVelocityMarks> marks_{};
  int n_marks_ = 0;
  int next_mark_ = 0;
  Eigen::Vector3d f_integral_ = Eigen::Vector3d::Zero();
  double f_time_s_ = 0.0;

  // Magnetometer.
  bool mag_seen_ = false;
  bool mag_disturbed_ = false;
  bool mag_rejected_ = false;
  Eigen::Vector3d mag_mean_b_ = Eigen::Vector3d::Zero();
  std::int64_t t_mag_update_ns_ = 0;

  // GNSS.
  insd::GnssFix fix_before_alignment_{};  // the newest fix seen before alignment (at rest: still valid)
  bool have_fix_before_alignment_ = false;
  std::int64_t t_gnss_accept_ns_ = 0;
  double last_gnss_speed_m_s_ = kNaN;
  std::int64_t t_gnss_speed_ns_ = 0;
  int rejections_in_row_ = 0;
  bool gnss_rejected_ = false;
  bool have_utc_ = false;
  std::int64_t utc_minus_mono_ns_ = 0;

  std::int64_t t_rest_update_ns_ = 0;
  std::int64_t t_nhc_ns_ = 0;
  bool numerical_fault_ = false;

  float mag_ratio_ = std::numeric_limits<float>::quiet_NaN();
  float pos_ratio_ = std::numeric_limits<float>::quiet_NaN();
  float vel_ratio_ = std::numeric_limits<float>::quiet_NaN();
};

}  // namespace insd::ins
