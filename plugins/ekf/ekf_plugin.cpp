// The "ekf" estimator plugin: adapts the attitude EKF cores (libs/attitude) to the runtime.
// attitude_model = "quaternion" (default, attitude::Mekf) or "euler" (the seed's method,
// attitude::EulerEkf). position_model is declared for the INS library to come ("none" only).
#include <cmath>
#include <limits>

#include "ekf_options.hpp"
#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"
#include "insd/attitude/nav_output.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/plugin.hpp"

namespace {

using insd::ekf_plugin::AttitudeModel;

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
    mekf_.set_site_field(cfg_.site_field_ned_uT);
    euler_.set_site_field(cfg_.site_field_ned_uT);
    return insd::Status::ok();
  }

  void on_imu(const insd::ImuSample& s) override {
    if ((s.flags & insd::kImuGyroValid) == 0) return;
    const double dt_s = imu_clock_.step(s.t_ns, cfg_.nominal_dt_s, 0.5);
    if (dt_s <= 0.0) return;  // out of order: dropped
    last_imu_t_ns_ = s.t_ns;
    const Eigen::Vector3d gyro = insd::navmath::to_eigen(s.gyro_rad_s);
    const Eigen::Vector3d accel = insd::navmath::to_eigen(s.accel_m_s2);
    const bool accel_ok = (s.flags & insd::kImuAccelValid) != 0 && (s.flags & insd::kImuAccelSaturated) == 0;
    if (cfg_.model == AttitudeModel::kEuler) {
      accel_ok ? euler_.update_imu(gyro, accel, dt_s) : euler_.update_gyro(gyro, dt_s);
    } else {
      accel_ok ? mekf_.update_imu(gyro, accel, dt_s) : mekf_.update_gyro(gyro, dt_s);
    }
  }

  void on_mag(const insd::MagSample& s) override {
    if ((s.flags & insd::kMagValid) == 0 || (s.flags & insd::kMagSaturated) != 0) return;
    const double dt_s = mag_clock_.step(s.t_ns, cfg_.nominal_dt_s, 1.0);
    if (dt_s <= 0.0) return;
    last_mag_t_ns_ = s.t_ns;
    const Eigen::Vector3d m = insd::navmath::to_eigen(s.mag_uT);
    cfg_.model == AttitudeModel::kEuler ? euler_.update_mag(m, dt_s) : mekf_.update_mag(m, dt_s);
  }

  void on_gnss(const insd::GnssFix&) override {}

  void output(insd::NavState& out) const override {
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
    if (!h->initialising) out.validity |= insd::kNavAttitudeValid;
    if (!h->initialising && h->heading_initialised && mag_fresh) out.validity |= insd::kNavHeadingValid;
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
  }

 private:
  insd::ekf_plugin::EkfConfig cfg_;
  insd::attitude::Mekf mekf_;
  insd::attitude::EulerEkf euler_;
  insd::attitude::SampleClock imu_clock_;
  insd::attitude::SampleClock mag_clock_;
  std::int64_t last_imu_t_ns_ = 0;
  std::int64_t last_mag_t_ns_ = 0;
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, EkfEstimator, "ekf", "1.0",
                     "attitude EKF: quaternion error-state (default) or the seed's Euler model",
                     insd::ekf_plugin::kOptions)
