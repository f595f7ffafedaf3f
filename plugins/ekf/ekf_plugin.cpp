// The "ekf" estimator plugin: adapts the attitude EKF cores (libs/attitude) to the runtime.
// attitude_model = "quaternion" (default, attitude::Mekf) or "euler" (the seed's method,
// attitude::EulerEkf), and position_model = "ins" (default, ins::InsEstimator: the records'
// adapter of ins::InsFilter, the 15-state INS/GNSS filter) or "seed" (ins::SeedPosition: the
// paper's double integration) or "none".
//
// The attitude filter always runs. With "ins", the published estimate is the INS's as soon as
// it has a position (GNSS-aided: its attitude, velocity and position are one consistent state);
// before the first fix, and without GNSS, it is the attitude filter's, which needs no GNSS.
// With "seed", attitude comes from the attitude filter and velocity/position from the seed's
// integration (as in the paper).
#include <cmath>
#include <limits>

#include "ekf_options.hpp"
#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"
#include "insd/attitude/nav_output.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/seed_position.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/plugin.hpp"

namespace {

using insd::ekf_plugin::AttitudeModel;
using insd::ekf_plugin::PositionModel;

const toml::table& sub_table(const toml::table& t, const char* key) {
  static const toml::table kEmpty;
  const toml::table* sub = t[key].as_table();
  return sub ? *sub : kEmpty;
}

// Without a magnetometer sample for this long, heading is free-running.
constexpr std::int64_t kMagTimeout_ns = 1'000'000'000;

std::uint32_t health_bits(const insd::attitude::EkfHealth& h, bool mag_fresh) {
  std::uint32_t bits = 0;
  if (h.initialising) bits |= insd::kHealthInitialising;
  if (h.accel_rejected) bits |= insd::kHealthAccelRejected;
  if (h.accel_down_weighted) bits |= insd::kHealthAccelDownWeighted;
  if (h.mag_rejected) bits |= insd::kHealthMagRejected;
  if (h.mag_disturbed) bits |= insd::kHealthMagDisturbed;
  if (h.at_rest) bits |= insd::kHealthAtRest;
  if (h.numerical_fault) bits |= insd::kHealthNumericalFault;
  if (h.covariance_bound) bits |= insd::kHealthCovarianceBound;
  if (!mag_fresh || !h.heading_initialised) bits |= insd::kHealthNoMag;
  return bits;
}

// Variances of a small Euler-angle error expressed as rotations about N, E, D.
Eigen::Vector3d euler_var_to_ned(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d J;
  J.col(0) = rz * ry * Eigen::Vector3d::UnitX();
  J.col(1) = rz * Eigen::Vector3d::UnitY();
  J.col(2) = Eigen::Vector3d::UnitZ();
  return (J * P * J.transpose()).diagonal();
}

class EkfEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    cfg_ = insd::ekf_plugin::read_config(cfg);
    mekf_ = insd::attitude::Mekf(cfg_.mekf);
    euler_ = insd::attitude::EulerEkf(cfg_.euler);
    leveled_ = false;
    mekf_.set_site_field(cfg_.site_field_ned_uT);
    euler_.set_site_field(cfg_.site_field_ned_uT);
    if (cfg_.position == PositionModel::kIns) {
      const insd::Status st = ins_.configure(
          insd::PluginConfig{sub_table(cfg.options, "ins"), cfg.instance_name, cfg.config_path, cfg.site});
      if (!st) return insd::Status::error("[estimator.ekf.ins]: " + st.message());
    } else if (cfg_.position == PositionModel::kSeed) {
      const insd::Status st = seed_.configure(
          insd::PluginConfig{sub_table(cfg.options, "seed"), cfg.instance_name, cfg.config_path, cfg.site});
      if (!st) return insd::Status::error("[estimator.ekf.seed]: " + st.message());
    }
    return insd::Status::ok();
  }

  void on_imu(const insd::ImuSample& s) override {
    if (cfg_.position == PositionModel::kIns) ins_.on_imu(s);
    if (cfg_.position == PositionModel::kSeed) seed_.on_imu(s);
    if ((s.flags & insd::kImuGyroValid) == 0) return;
    const double dt_s = imu_clock_.step(s.t_ns, cfg_.nominal_dt_s, 0.5);
    if (dt_s <= 0.0) return;  // out of order: dropped
    last_imu_t_ns_ = s.t_ns;
    const Eigen::Vector3d gyro = insd::navmath::to_eigen(s.gyro_rad_s);
    const Eigen::Vector3d accel = insd::navmath::to_eigen(s.accel_m_s2);
    const bool accel_ok = (s.flags & insd::kImuAccelValid) != 0 && (s.flags & insd::kImuAccelSaturated) == 0;
    const bool levelling = attitude_health().initialising;  // this sample only levels the filter
    if (cfg_.model == AttitudeModel::kEuler) {
      accel_ok ? euler_.update_imu(gyro, accel, dt_s) : euler_.update_gyro(gyro, dt_s);
    } else {
      accel_ok ? mekf_.update_imu(gyro, accel, dt_s) : mekf_.update_gyro(gyro, dt_s);
    }
    const insd::attitude::EkfHealth& h = attitude_health();
    if (accel_ok && !levelling && !h.initialising && !h.accel_down_weighted && !h.accel_rejected) leveled_ = true;
  }

  void on_mag(const insd::MagSample& s) override {
    if (cfg_.position == PositionModel::kIns) ins_.on_mag(s);
    if (cfg_.position == PositionModel::kSeed) seed_.on_mag(s);
    if ((s.flags & insd::kMagValid) == 0 || (s.flags & insd::kMagSaturated) != 0) return;
    const double dt_s = mag_clock_.step(s.t_ns, cfg_.nominal_dt_s, 1.0);
    if (dt_s <= 0.0) return;
    last_mag_t_ns_ = s.t_ns;
    const Eigen::Vector3d m = insd::navmath::to_eigen(s.mag_uT);
    cfg_.model == AttitudeModel::kEuler ? euler_.update_mag(m, dt_s) : mekf_.update_mag(m, dt_s);
  }

  void on_gnss(const insd::GnssFix& fix) override {
    if (cfg_.position == PositionModel::kIns) ins_.on_gnss(fix);
    if (cfg_.position == PositionModel::kSeed) seed_.on_gnss(fix);
  }

  void output(insd::NavState& out) const override {
    attitude_output(out);
    if (cfg_.position == PositionModel::kIns) {
      ins_.output(position_scratch_);
      if (position_scratch_.validity & insd::kNavPositionValid) {
        out = position_scratch_;  // GNSS-aided: the INS's whole state
        insd::attitude::set_estimator_name(out, "ekf");
      }
    } else if (cfg_.position == PositionModel::kSeed) {
      seed_.output(position_scratch_);
      const insd::NavState& p = position_scratch_;
      out.v_ned_m_s = p.v_ned_m_s;
      out.p_ned_m = p.p_ned_m;
      out.lat_deg = p.lat_deg;
      out.lon_deg = p.lon_deg;
      out.alt_m = p.alt_m;
      out.origin_lat_deg = p.origin_lat_deg;
      out.origin_lon_deg = p.origin_lon_deg;
      out.origin_alt_m = p.origin_alt_m;
      out.vel_var_m2_s2 = p.vel_var_m2_s2;
      out.pos_var_m2 = p.pos_var_m2;
      out.validity |= p.validity & (insd::kNavVelocityValid | insd::kNavPositionValid);
    }
  }

  const insd::attitude::EkfHealth& attitude_health() const {
    return cfg_.model == AttitudeModel::kEuler ? euler_.state().health : mekf_.state().health;
  }

  void attitude_output(insd::NavState& out) const {
    const bool mag_fresh = last_mag_t_ns_ != 0 && last_imu_t_ns_ - last_mag_t_ns_ < kMagTimeout_ns;
    const insd::attitude::EkfHealth* h = nullptr;
    if (cfg_.model == AttitudeModel::kEuler) {
      const auto& st = euler_.state();
      h = &st.health;
      insd::attitude::fill_attitude(out, euler_.q_nb(), st.rate_rad_s, st.gyro_bias_rad_s);
      out.att_var_rad2 = insd::navmath::to_array(euler_var_to_ned(st.euler_rad, st.P));
      out.gyro_bias_var = insd::kNaN3;  // not estimated by the seed's model
    } else {
      const auto& st = mekf_.state();
      h = &st.health;
      insd::attitude::fill_attitude(out, st.q_nb, st.rate_rad_s, st.gyro_bias_rad_s);
      out.att_var_rad2 = insd::navmath::to_array(Eigen::Vector3d(st.P.diagonal().head<3>()));
      out.gyro_bias_var = insd::navmath::to_array(Eigen::Vector3d(st.P.diagonal().tail<3>()));
    }
    out.t_ns = last_imu_t_ns_;
    insd::attitude::set_estimator_name(out, "ekf");
    out.health = health_bits(*h, mag_fresh);
    out.validity = 0;
    // Levelled from the first accelerometer sample, the tilt is only as good as that sample was
    // gravity alone: a vehicle accelerating from its first sample (|f| away from g, so every
    // update is down-weighted) has a tilt off by the acceleration over g. The attitude is
    // declared valid once one update has seen gravity alone, or once the INS has aligned.
    const bool ins_aligned = cfg_.position == PositionModel::kIns && ins_.aligned();
    if (!h->initialising && (leveled_ || ins_aligned)) out.validity |= insd::kNavAttitudeValid;
    if ((out.validity & insd::kNavAttitudeValid) && h->heading_initialised && mag_fresh)
      out.validity |= insd::kNavHeadingValid;
    out.accel_test_ratio = static_cast<float>(h->accel_test_ratio);
    out.mag_test_ratio = static_cast<float>(h->mag_test_ratio);
  }

  void reinitialise(const insd::NavState& from) override {
    const Eigen::Quaterniond q = insd::navmath::to_eigen(from.q_nb);
    Eigen::Vector3d bias = insd::navmath::to_eigen(from.gyro_bias_rad_s);
    if (!bias.allFinite()) bias.setZero();
    const bool usable = q.coeffs().allFinite() && q.norm() > 0.5;
    if (cfg_.model == AttitudeModel::kEuler) {
      usable ? euler_.reset_to(q, bias) : euler_.reset();
    } else {
      usable ? mekf_.reset_to(q, bias) : mekf_.reset();
    }
    // Taken over from an estimator that declared its attitude valid: levelled already.
    leveled_ = usable && (from.validity & insd::kNavAttitudeValid) != 0;
    if (cfg_.position == PositionModel::kIns) ins_.reinitialise(from);
    if (cfg_.position == PositionModel::kSeed) seed_.reinitialise(from);
  }

  // State persistence: the attitude filter's gyro bias and learnt field reference, and the INS's
  // biases once it is aligned (GNSS-aided, it separates the accelerometer bias from tilt).
  bool export_state(insd::EstimatorState& out) const override {
    const bool euler = cfg_.model == AttitudeModel::kEuler;
    const insd::attitude::EkfHealth& h = euler ? euler_.state().health : mekf_.state().health;
    if (h.initialising && !imported_) return false;
    out = insd::EstimatorState{};
    out.t_ns = last_imu_t_ns_;
    out.gyro_bias_rad_s = insd::navmath::to_array(euler ? euler_.state().gyro_bias_rad_s : mekf_.state().gyro_bias_rad_s);
    out.valid = insd::kStateGyroBias;
    if (cfg_.position == PositionModel::kIns && ins_.aligned()) {
      out.gyro_bias_rad_s = insd::navmath::to_array(ins_.filter().x.gyro_bias_rad_s);
      out.accel_bias_m_s2 = insd::navmath::to_array(ins_.filter().x.accel_bias_m_s2);
      out.valid |= insd::kStateAccelBias;
    } else if (imported_ && (saved_.valid & insd::kStateAccelBias)) {
      out.accel_bias_m_s2 = saved_.accel_bias_m_s2;  // not re-learnt yet: keep what was saved
      out.valid |= insd::kStateAccelBias;
    }
    const insd::attitude::MagGateState& g = euler ? euler_.state().mag_gate : mekf_.state().mag_gate;
    if (g.valid && !g.fixed) {
      out.mag_ref_norm_uT = g.ref_norm_uT;
      out.mag_ref_dip_rad = g.ref_dip_rad;
      out.valid |= insd::kStateMagReference;
    }
    return true;
  }

  bool import_state(const insd::EstimatorState& saved) override {
    if ((saved.valid & insd::kStateGyroBias) == 0) return false;
    const Eigen::Vector3d bias = insd::navmath::to_eigen(saved.gyro_bias_rad_s);
    auto apply = [&](auto& filter) {
      auto st = filter.state();
      st.gyro_bias_rad_s = bias;
      // A site field is fixed and wins; a learnt reference is taken up where it was left.
      if ((saved.valid & insd::kStateMagReference) && !st.mag_gate.fixed) {
        st.mag_gate.ref_norm_uT = saved.mag_ref_norm_uT;
        st.mag_gate.ref_dip_rad = saved.mag_ref_dip_rad;
        st.mag_gate.valid = true;
      }
      filter.set_state(st);
    };
    cfg_.model == AttitudeModel::kEuler ? apply(euler_) : apply(mekf_);
    if (cfg_.position == PositionModel::kIns) {
      const Eigen::Vector3d accel_bias = (saved.valid & insd::kStateAccelBias)
                                             ? insd::navmath::to_eigen(saved.accel_bias_m_s2)
                                             : Eigen::Vector3d::Zero();
      ins_.seed_biases(bias, accel_bias);
    }
    saved_ = saved;
    imported_ = true;
    return true;
  }

 private:
  insd::ekf_plugin::EkfConfig cfg_;
  insd::attitude::Mekf mekf_;
  insd::attitude::EulerEkf euler_;
  insd::attitude::SampleClock imu_clock_;
  insd::attitude::SampleClock mag_clock_;
  insd::ins::InsEstimator ins_;
  insd::ins::SeedPosition seed_;
  mutable insd::NavState position_scratch_{};  // output() is const; kept off the stack (1 KB)
  std::int64_t last_imu_t_ns_ = 0;
  std::int64_t last_mag_t_ns_ = 0;
  insd::EstimatorState saved_{};  // what import_state() started from
  bool imported_ = false;
  bool leveled_ = false;  // an accelerometer update has seen gravity alone (see attitude_output)
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, EkfEstimator, "ekf", "1.0",
                     "attitude EKF (quaternion error-state, or the seed's Euler model) with INS/GNSS or the seed's position",
                     insd::ekf_plugin::kOptions)
