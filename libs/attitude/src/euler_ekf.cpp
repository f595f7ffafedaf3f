#include "insd/attitude/euler_ekf.hpp"

#include <algorithm>
#include <cmath>

#include "insd/attitude/alignment.hpp"
#include "insd/attitude/euler_model.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::attitude {

namespace {
using Mat3 = Eigen::Matrix3d;
}  // namespace

EulerEkf::EulerEkf(const EulerEkfParams& params)
    : p_(params), rest_(rest_config(params.rest)), gate_(params.mag) {
  reset();
}

void EulerEkf::reset() {
  const MagGateState keep = gate_.state();
  s_ = EulerEkfState{};
  rest_.reset();
  gate_.restore(keep);
  gate_.reset_learnt();
  s_.P = Eigen::Vector3d(p_.init_tilt_sigma_rad * p_.init_tilt_sigma_rad,
                         p_.init_tilt_sigma_rad * p_.init_tilt_sigma_rad, M_PI * M_PI)
             .asDiagonal();
}

void EulerEkf::reset_to(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias_rad_s) {
  reset();
  s_.euler_rad = navmath::euler_from_quat(q_nb);
  s_.gyro_bias_rad_s = gyro_bias_rad_s;
  s_.P(2, 2) = p_.init_heading_sigma_rad * p_.init_heading_sigma_rad;
  s_.health.initialising = false;
  s_.health.heading_initialised = true;
}

void EulerEkf::set_state(const EulerEkfState& s) {
  s_ = s;
  rest_.restore(s.rest);
  gate_.restore(s.mag_gate);
}

Eigen::Quaterniond EulerEkf::q_nb() const { return navmath::quat_from_euler(s_.euler_rad); }

void EulerEkf::update_imu(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2,
                          double dt_s) {
  if (!gyro_rad_s.allFinite() || !accel_m_s2.allFinite() || !(dt_s > 0.0)) return;
  if (s_.health.initialising) {
    if (accel_m_s2.norm() > 1e-3) {
      s_.euler_rad = navmath::euler_from_quat(align_from_accel(accel_m_s2));
      s_.euler_rad.z() = 0.0;
      s_.health.initialising = false;
    }
    return;
  }
  s_.health.at_rest = rest_.update(gyro_rad_s, accel_m_s2, dt_s, s_.gyro_bias_rad_s);
  s_.rest = rest_.state();
  if (s_.health.at_rest) {
    const double k = std::clamp(dt_s / p_.rest_bias_tau_s, 0.0, 1.0);
    s_.gyro_bias_rad_s += k * (rest_.gyro_mean_rad_s() - s_.gyro_bias_rad_s);
  }
  update_gyro(gyro_rad_s, dt_s);
  update_accel(accel_m_s2);
  guard();
}

void EulerEkf::update_gyro(const Eigen::Vector3d& gyro_rad_s, double dt_s) {
  if (!gyro_rad_s.allFinite() || !(dt_s > 0.0) || s_.health.initialising) return;
  s_.rate_rad_s = gyro_rad_s - s_.gyro_bias_rad_s;
  const Eigen::Vector3d e0 = s_.euler_rad;
  // Linearised about the start of the step: Phi = I + F h, Q = G Sigma G^T h (eq. 5).
  const Mat3 F = euler_model::euler_rates_jacobian_state(e0, s_.rate_rad_s);
  const Mat3 G = euler_model::euler_rates_jacobian_rate(e0);
  s_.euler_rad = euler_model::rk4_step(e0, s_.rate_rad_s, dt_s);  // eq. (2)-(4)
  s_.euler_rad.x() = navmath::wrap_pi(s_.euler_rad.x());
  s_.euler_rad.z() = navmath::wrap_pi(s_.euler_rad.z());
  const Mat3 phi = Mat3::Identity() + F * dt_s;
  const double q = p_.gyro_noise_rad_s_rthz * p_.gyro_noise_rad_s_rthz * dt_s;
  s_.P = phi * s_.P * phi.transpose() + G * G.transpose() * q;
}

void EulerEkf::update_accel(const Eigen::Vector3d& accel_m_s2) {
  auto& h = s_.health;
  const double f_norm = accel_m_s2.norm();
  if (!accel_m_s2.allFinite() || !(f_norm > 1e-3) || h.initialising) return;
  const double dyn = std::abs(f_norm - p_.gravity_m_s2);
  h.accel_down_weighted = false;
  if (dyn > p_.accel_reject_m_s2) {
    h.accel_rejected = true;
    h.accel_test_ratio = dyn / p_.accel_reject_m_s2;
    return;
  }
  const Eigen::Vector3d z = accel_m_s2 * (p_.gravity_m_s2 / f_norm);
  const Eigen::Vector3d nu = z - euler_model::specific_force_at_rest(s_.euler_rad, p_.gravity_m_s2);
  const Mat3 H = euler_model::specific_force_jacobian(s_.euler_rad, p_.gravity_m_s2);
  const double sigma = p_.accel_noise_m_s2 + p_.accel_dyn_gain * dyn;
  h.accel_down_weighted = sigma > 1.5 * p_.accel_noise_m_s2;
  const double r = sigma * sigma;
  const Mat3 S = H * s_.P * H.transpose() + Mat3::Identity() * r;
  const Mat3 S_inv = S.inverse();
  h.accel_test_ratio = nu.dot(S_inv * nu) / p_.accel_gate_chi2;
  if (h.accel_test_ratio > 1.0) {
    h.accel_rejected = true;
    return;
  }
  h.accel_rejected = false;
  const Mat3 K = s_.P * H.transpose() * S_inv;
  s_.euler_rad += K * nu;
  const Mat3 I_KH = Mat3::Identity() - K * H;
  s_.P = I_KH * s_.P * I_KH.transpose() + K * r * K.transpose();
}

void EulerEkf::update_mag(const Eigen::Vector3d& mag_uT, double dt_s) {
  auto& h = s_.health;
  if (!mag_uT.allFinite() || !(mag_uT.norm() > 1e-6) || !(dt_s > 0.0) || h.initialising) return;
  // eq. (7)-(9), ZYX form; true heading = magnetic + declination.
  const double psi_m = navmath::wrap_pi(
      euler_model::tilt_compensated_heading(s_.euler_rad.x(), s_.euler_rad.y(), mag_uT) +
      p_.declination_rad);
  const Eigen::Vector3d m_n = q_nb() * mag_uT;
  if (!h.heading_initialised) {
    s_.euler_rad.z() = psi_m;
    s_.P.row(2).setZero();
    s_.P.col(2).setZero();
    s_.P(2, 2) = p_.init_heading_sigma_rad * p_.init_heading_sigma_rad;
    h.heading_initialised = true;
    gate_.accept(navmath::quat_from_euler(s_.euler_rad) * mag_uT, dt_s);
    s_.mag_gate = gate_.state();
    return;
  }
  const bool ok = gate_.accept(m_n, dt_s);
  s_.mag_gate = gate_.state();
  h.mag_disturbed = !ok;
  if (!ok) {
    h.mag_rejected = true;
    return;
  }
  const double nu = navmath::wrap_pi(psi_m - s_.euler_rad.z());
  const double r = p_.heading_noise_rad * p_.heading_noise_rad;
  const double S = s_.P(2, 2) + r;
  h.mag_test_ratio = nu * nu / S / p_.mag_gate_chi2;
  if (h.mag_test_ratio > 1.0) {
    h.mag_rejected = true;
    return;
  }
  h.mag_rejected = false;
  // H = (0, 0, 1); only yaw moves, so the magnetometer cannot tilt the estimate.
  Eigen::Vector3d K = s_.P.col(2) / S;
  K.x() = 0.0;
  K.y() = 0.0;
  s_.euler_rad.z() = navmath::wrap_pi(s_.euler_rad.z() + K.z() * nu);
  Mat3 I_KH = Mat3::Identity();
  I_KH.col(2) -= K;
  s_.P = I_KH * s_.P * I_KH.transpose() + K * r * K.transpose();
  guard();
}

void EulerEkf::guard() {
  s_.P = 0.5 * (s_.P + s_.P.transpose());
  if (std::abs(s_.euler_rad.y()) > p_.max_pitch_rad) {
    // eq. (1) is singular at +-90 deg pitch: stay just short of it and say so.
    s_.euler_rad.y() = std::copysign(p_.max_pitch_rad, s_.euler_rad.y());
    s_.health.numerical_fault = true;
  }
  if (!s_.euler_rad.allFinite() || !s_.P.allFinite() || (s_.P.diagonal().array() < 0.0).any()) {
    reset();
    s_.health.numerical_fault = true;
  }
}

}  // namespace insd::attitude
