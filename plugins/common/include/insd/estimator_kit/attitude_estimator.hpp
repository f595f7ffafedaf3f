// The adapter of an attitude core (libs/attitude: Mekf, EulerEkf, ComplementaryFilter, or a new
// one) to the plugin contract: what every attitude estimator does alike, written once.
//
//   - records -> core calls: the valid/saturated flags, each stream's sample time (SampleClock,
//     the nominal one when a stamp is unusable), gyro-only propagation without a usable
//     accelerometer;
//   - NavState: attitude, rate, gyro bias, the health bits mapped from the core's health, the
//     magnetometer timeout (no sample for 1 s: heading free-running, kHealthNoMag), validity;
//   - reinitialise (failover recovery) from another estimate;
//   - export/import of the learnt gyro bias and magnetic reference (state persistence).
//
// A plugin derives from AttitudeEstimator<Core>, reads its options in configure() into the core's
// parameters and calls setup(); if its core has a covariance it overrides fill_uncertainty(). A
// core is anything with update_imu(gyro, accel, dt), update_gyro(gyro, dt), update_mag(m, dt),
// q_nb(), reset(), reset_to(q, bias), state()/set_state() where the state has gyro_bias_rad_s,
// rate_rad_s, mag_gate (MagGateState) and health (initialising, heading_initialised,
// accel_rejected, accel_down_weighted, mag_rejected, mag_disturbed, at_rest; optionally
// numerical_fault, covariance_bound, accel_test_ratio, mag_test_ratio). See
// docs/adding-an-estimator.md.
//
// Real-time after setup(): no allocation, no locks, no logging.
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/attitude/nav_output.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/plugin.hpp"

namespace insd::estimator_kit {

// Without a magnetometer sample for this long, heading is free-running.
inline constexpr std::int64_t kMagTimeout_ns = 1'000'000'000;

struct AttitudeSettings {
  std::string_view name = "";  // NavState::estimator (a string literal: the plugin's name)
  double nominal_dt_s = 0.01;  // sample time when a stream's stamps are unusable
  // true: the attitude is declared valid only once an accelerometer update has seen gravity alone
  // (a filter levelled from its first sample while accelerating is tilted by acceleration / g;
  // the ekf), or once another filter of the plugin (an INS) has aligned. false: as soon as the
  // core has levelled (the complementary filter).
  bool valid_after_gravity_alone = false;
};

// The attitude half of a plugin, whatever its core: what a plugin composing it with a position
// core (AttitudeWithPosition) needs beside the Estimator interface.
class AttitudePart : public Estimator {
 public:
  void output(NavState& out) const override { output_attitude(out, false); }
  // aligned_elsewhere: another filter of the same plugin (an INS) vouches for the attitude.
  virtual void output_attitude(NavState& out, bool aligned_elsewhere) const = 0;
};

template <class Core>
class AttitudeEstimator : public AttitudePart {
 public:
  void on_imu(const ImuSample& s) override {
    if ((s.flags & kImuGyroValid) == 0) return;
    const double dt_s = imu_clock_.step(s.t_ns, settings_.nominal_dt_s, 0.5);
    if (dt_s <= 0.0) return;  // out of order: dropped
    last_imu_t_ns_ = s.t_ns;
    const Eigen::Vector3d gyro = navmath::to_eigen(s.gyro_rad_s);
    const bool accel_ok = (s.flags & kImuAccelValid) != 0 && (s.flags & kImuAccelSaturated) == 0;
    const bool levelling = core_.state().health.initialising;  // this sample only levels the core
    if (accel_ok) {
      core_.update_imu(gyro, navmath::to_eigen(s.accel_m_s2), dt_s);
    } else {
      core_.update_gyro(gyro, dt_s);
    }
    const auto& h = core_.state().health;
    if (accel_ok && !levelling && !h.initialising && !h.accel_down_weighted && !h.accel_rejected) leveled_ = true;
  }

  void on_mag(const MagSample& s) override {
    if ((s.flags & kMagValid) == 0 || (s.flags & kMagSaturated) != 0) return;
    const double dt_s = mag_clock_.step(s.t_ns, settings_.nominal_dt_s, 1.0);
    if (dt_s <= 0.0) return;
    last_mag_t_ns_ = s.t_ns;
    core_.update_mag(navmath::to_eigen(s.mag_uT), dt_s);
  }

  void on_gnss(const GnssFix&) override {}

  void output_attitude(NavState& out, bool aligned_elsewhere) const override {
    const auto& st = core_.state();
    const auto& h = st.health;
    attitude::fill_attitude(out, core_.q_nb(), st.rate_rad_s, st.gyro_bias_rad_s);
    out.t_ns = last_imu_t_ns_;
    attitude::set_estimator_name(out, settings_.name);
    const bool mag_fresh = last_mag_t_ns_ != 0 && last_imu_t_ns_ - last_mag_t_ns_ < kMagTimeout_ns;
    out.health = health_bits(h, mag_fresh);
    out.validity = 0;
    const bool vouched = !settings_.valid_after_gravity_alone || leveled_ || aligned_elsewhere;
    if (!h.initialising && vouched) out.validity |= kNavAttitudeValid;
    if ((out.validity & kNavAttitudeValid) && h.heading_initialised && mag_fresh) out.validity |= kNavHeadingValid;
    // No position to align: aligned once the attitude is valid (gravity, and the field if any).
    const bool attitude_valid = (out.validity & kNavAttitudeValid) != 0;
    out.alignment = static_cast<std::uint8_t>(attitude_valid ? AlignmentKind::kAttitudeOnly : AlignmentKind::kNone);
    out.alignment_wait = attitude_valid ? std::uint8_t{0} : std::uint8_t{kAlignWaitGravity};
    out.accel_test_ratio = kNoRatio;
    out.mag_test_ratio = kNoRatio;
    if constexpr (requires { h.accel_test_ratio; h.mag_test_ratio; }) {
      out.accel_test_ratio = static_cast<float>(h.accel_test_ratio);
      out.mag_test_ratio = static_cast<float>(h.mag_test_ratio);
    }
    fill_uncertainty(out);
  }

  void reinitialise(const NavState& from) override {
    const Eigen::Quaterniond q = navmath::to_eigen(from.q_nb);
    Eigen::Vector3d bias = navmath::to_eigen(from.gyro_bias_rad_s);
    if (!bias.allFinite()) bias.setZero();
    const bool usable = q.coeffs().allFinite() && q.norm() > 0.5;
    usable ? core_.reset_to(q, bias) : core_.reset();
    // Taken over from an estimator that declared its attitude valid: levelled already.
    leveled_ = usable && (from.validity & kNavAttitudeValid) != 0;
  }

  // The gyro bias and a learnt (not the site's) magnetic reference.
  bool export_state(EstimatorState& out) const override {
    const auto& st = core_.state();
    if (st.health.initialising && !imported_) return false;
    out = EstimatorState{};
    out.t_ns = last_imu_t_ns_;
    out.gyro_bias_rad_s = navmath::to_array(st.gyro_bias_rad_s);
    out.valid = kStateGyroBias;
    if (st.mag_gate.valid && !st.mag_gate.fixed) {
      out.mag_ref_norm_uT = st.mag_gate.ref_norm_uT;
      out.mag_ref_dip_rad = st.mag_gate.ref_dip_rad;
      out.valid |= kStateMagReference;
    }
    return true;
  }

  bool import_state(const EstimatorState& saved) override {
    if ((saved.valid & kStateGyroBias) == 0) return false;
    auto st = core_.state();
    st.gyro_bias_rad_s = navmath::to_eigen(saved.gyro_bias_rad_s);
    // A site field is fixed and wins; a learnt reference is taken up where it was left.
    if ((saved.valid & kStateMagReference) && !st.mag_gate.fixed) {
      st.mag_gate.ref_norm_uT = saved.mag_ref_norm_uT;
      st.mag_gate.ref_dip_rad = saved.mag_ref_dip_rad;
      st.mag_gate.valid = true;
    }
    core_.set_state(st);
    imported_ = true;
    return true;
  }

  const Core& core() const { return core_; }

 protected:
  // From configure(): the core built from the plugin's options, and how to present it.
  void setup(Core core, const AttitudeSettings& settings) {
    core_ = std::move(core);
    settings_ = settings;
    imu_clock_ = {};
    mag_clock_ = {};
    last_imu_t_ns_ = 0;
    last_mag_t_ns_ = 0;
    leveled_ = false;
    imported_ = false;
  }

  // Attitude and gyro bias variances. A core without a covariance says so rather than invent one.
  virtual void fill_uncertainty(NavState& out) const {
    out.att_var_rad2 = kNaN3;
    out.gyro_bias_var = kNaN3;
  }

 private:
  static constexpr float kNoRatio = std::numeric_limits<float>::quiet_NaN();

  template <class Health>
  static std::uint32_t health_bits(const Health& h, bool mag_fresh) {
    std::uint32_t bits = 0;
    if (h.initialising) bits |= kHealthInitialising;
    if (h.accel_rejected) bits |= kHealthAccelRejected;
    if (h.accel_down_weighted) bits |= kHealthAccelDownWeighted;
    if (h.mag_rejected) bits |= kHealthMagRejected;
    if (h.mag_disturbed) bits |= kHealthMagDisturbed;
    if (h.at_rest) bits |= kHealthAtRest;
    if constexpr (requires { h.numerical_fault; h.covariance_bound; }) {
      if (h.numerical_fault) bits |= kHealthNumericalFault;
      if (h.covariance_bound) bits |= kHealthCovarianceBound;
    }
    if (!mag_fresh || !h.heading_initialised) bits |= kHealthNoMag;
    return bits;
  }

  Core core_{};
  AttitudeSettings settings_{};
  attitude::SampleClock imu_clock_;
  attitude::SampleClock mag_clock_;
  std::int64_t last_imu_t_ns_ = 0;
  std::int64_t last_mag_t_ns_ = 0;
  bool leveled_ = false;   // an accelerometer update has seen gravity alone (valid_after_gravity_alone)
  bool imported_ = false;  // started from a saved state: worth saving again from the start
};

}  // namespace insd::estimator_kit
