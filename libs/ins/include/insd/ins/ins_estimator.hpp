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
#include "insd/ins/ins_options.hpp"
#include "insd/ins/ins_state.hpp"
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
    state_.kf.x.gyro_bias_rad_s = gyro_rad_s;
    state_.kf.x.accel_bias_m_s2 = accel_m_s2;
    state_.biases_seeded = true;
  }

  // Introspection for tests and tools.
  bool aligned() const { return state_.aligned; }
  bool heading_known() const { return state_.heading_known; }
  bool position_known() const { return state_.position_known; }
  bool at_rest() const { return state_.at_rest; }
  const ErrorStateFilter& filter() const { return state_.kf; }
  const InsState& state() const { return state_; }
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
  // The rejection policy: the health flag from both verdicts, a reset to the fix after a run of
  // rejected positions (gnss_rejection_policy.hpp).
  void apply_gnss_verdicts(const insd::GnssFix& fix, bool has_vel, const Eigen::Vector2d& v_ne,
                           bool position_accepted, bool velocity_accepted);
  void check_numerics();

  InsParams params_{};
  insd::SiteInfo site_{};
  ProcessNoise q_{};
  double declination_rad_ = 0.0;
  Eigen::Vector3d field_ref_n_uT_ = Eigen::Vector3d::Constant(kNaN);
  RestDetector::Thresholds rest_thresholds_{};

  InsState state_{};

  // Not filter state: survive a reset.
  std::uint64_t dropped_ = 0;
  bool have_utc_ = false;
  std::int64_t utc_minus_mono_ns_ = 0;
};

}  // namespace insd::ins
