#include "insd/ins/motor_field_compensation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace insd::ins {

namespace {

// The rest reference is a running mean over this many samples at most (a later rest, after a
// landing, refreshes it), and is trusted after this many.
constexpr int kRestMeanSamples = 500;
constexpr int kRestTrustedSamples = 50;
// Below this thrust ratio the motors are idle or stopped: no field to learn, and the settling
// clock starts again.
constexpr double kMinThrustRatio = 0.05;

}  // namespace

void MotorFieldCompensation::configure(const MotorFieldParams& p) {
  p_ = p;
  reset();
}

void MotorFieldCompensation::reset() {
  coeff_uT_.setZero();
  p_uT2_ = Eigen::Matrix3d::Identity() * (p_.prior_uT * p_.prior_uT);
  thrust_ratio_ = 0.0;
  have_thrust_ = false;
  at_rest_ = true;
  running_s_ = 0.0;
  rest_ref_ned_uT_.setZero();
  rest_samples_ = 0;
  have_rest_ref_ = false;
}

void MotorFieldCompensation::observe_thrust(double dt_s, const Eigen::Vector3d& accel_b_m_s2, bool at_rest,
                                            double g_m_s2) {
  at_rest_ = at_rest;
  if (!std::isfinite(accel_b_m_s2.z()) || !(g_m_s2 > 0.0)) return;
  // Thrust pushes along body -z (FRD): the specific force's z is -T/m.
  const double r = std::max(0.0, -accel_b_m_s2.z() / g_m_s2);
  if (!have_thrust_ || !(dt_s > 0.0)) {
    thrust_ratio_ = r;
    have_thrust_ = true;
    return;
  }
  const double a = std::min(1.0, dt_s / (p_.thrust_tau_s + dt_s));
  thrust_ratio_ += a * (r - thrust_ratio_);
  running_s_ = thrust_ratio() >= kMinThrustRatio ? running_s_ + dt_s : 0.0;
}

void MotorFieldCompensation::observe_reference(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& mag_b_uT,
                                               const Eigen::Vector3d& accel_b_m_s2) {
  const double f_m_s2 = accel_b_m_s2.norm();
  const Eigen::Vector3d m_ned = q_nb * mag_b_uT;
  if (!m_ned.allFinite() || !std::isfinite(f_m_s2) || f_m_s2 < 1.0) return;
  const Eigen::Vector3d down_b = -accel_b_m_s2 / f_m_s2;  // at rest: the specific force points up
  const double down_uT = mag_b_uT.dot(down_b);
  const double horizontal_uT = (mag_b_uT - down_uT * down_b).norm();
  const double north_uT = m_ned.head<2>().norm();
  if (north_uT < 1e-3) return;
  const Eigen::Vector3d sample_ned(m_ned.x() / north_uT * horizontal_uT, m_ned.y() / north_uT * horizontal_uT,
                                   down_uT);
  rest_samples_ = std::min(rest_samples_ + 1, kRestMeanSamples);
  rest_ref_ned_uT_ += (sample_ned - rest_ref_ned_uT_) / static_cast<double>(rest_samples_);
  have_rest_ref_ = rest_samples_ >= kRestTrustedSamples;
}

void MotorFieldCompensation::set_site_reference(const Eigen::Vector3d& field_ned_uT) {
  have_site_ref_ = field_ned_uT.allFinite() && field_ned_uT.norm() > 1.0;
  site_ref_ned_uT_ = have_site_ref_ ? field_ned_uT : Eigen::Vector3d::Zero();
}

bool MotorFieldCompensation::learn(double dt_s, const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& mag_b_uT,
                                   double tilt_var_rad2) {
  if (dt_s > 0.0) p_uT2_.diagonal().array() += p_.walk_uT_sqrt_s * p_.walk_uT_sqrt_s * dt_s;
  const double r = thrust_ratio();
  if (!reference_known() || r < kMinThrustRatio || !settled() || !mag_b_uT.allFinite()) return false;
  const double max_tilt_rad = p_.max_tilt_sigma_deg * std::numbers::pi / 180.0;
  if (!(tilt_var_rad2 <= max_tilt_rad * max_tilt_rad)) return false;
  const Eigen::Vector3d ref_ned = reference_ned_uT();
  // The reading without the field learnt so far, levelled (NED; its heading does not matter).
  const Eigen::Vector3d m_ned = q_nb * (mag_b_uT - coeff_uT_ * r);
  const double h_uT = m_ned.head<2>().norm();
  if (h_uT < 1.0) return false;
  // Horizontal magnitude and vertical component against the reference's: linear in the error of
  // c along the measured horizontal direction and along down, both in body axes, times r.
  const Eigen::Vector3d along_b = q_nb.conjugate() * Eigen::Vector3d(m_ned.x() / h_uT, m_ned.y() / h_uT, 0.0);
  const Eigen::Vector3d down_b = q_nb.conjugate() * Eigen::Vector3d::UnitZ();
  Eigen::Matrix<double, 2, 3> h;
  h.row(0) = r * along_b.transpose();
  h.row(1) = r * down_b.transpose();
  const Eigen::Vector2d y(h_uT - ref_ned.head<2>().norm(), m_ned.z() - ref_ned.z());
  // A tilt error of sigma rad moves either component by up to |ref| sigma; it stays for
  // error_time_s, so a sample carries dt / error_time_s of an independent one's information.
  const double model_rad = p_.attitude_error_deg * std::numbers::pi / 180.0;
  const double correlated = std::max(1.0, p_.error_time_s / std::max(dt_s, 1e-3));
  const double sample_var = p_.sensor_noise_uT * p_.sensor_noise_uT +
                            ref_ned.squaredNorm() * (std::max(0.0, tilt_var_rad2) + model_rad * model_rad);
  const Eigen::Matrix2d hph = h * p_uT2_ * h.transpose();
  // A field the motors cannot make (a passing car, a steel roof): learn nothing from it. The gate
  // is one sample's spread; the weight below is one sample's share of the information.
  const Eigen::Matrix2d s_gate = hph + Eigen::Matrix2d::Identity() * sample_var;
  if (y.dot(s_gate.inverse() * y) > p_.gate_chi2) return false;
  const Eigen::Matrix2d s_inv = (hph + Eigen::Matrix2d::Identity() * (sample_var * correlated)).inverse();
  const Eigen::Matrix<double, 3, 2> k = p_uT2_ * h.transpose() * s_inv;
  // Capped: what one sample teaches is bounded whatever its residual. The gain is scaled, not
  // the step clipped, and the covariance follows the scaled gain (Joseph form), so a capped
  // sample also claims less: the heading gate keeps de-weighting what was not taken.
  const Eigen::Vector3d step_uT = k * y;
  const double max_step_uT = p_.max_rate_uT_s * std::max(dt_s, 0.0);
  const double scale = step_uT.norm() > max_step_uT ? max_step_uT / step_uT.norm() : 1.0;
  const Eigen::Matrix<double, 3, 2> k_taken = scale * k;
  coeff_uT_ += k_taken * y;
  const Eigen::Matrix3d i_kh = Eigen::Matrix3d::Identity() - k_taken * h;
  p_uT2_ = i_kh * p_uT2_ * i_kh.transpose() +
           k_taken * (Eigen::Matrix2d::Identity() * (sample_var * correlated)) * k_taken.transpose();
  p_uT2_ = 0.5 * (p_uT2_ + p_uT2_.transpose()).eval();
  return true;
}

double MotorFieldCompensation::heading_var_rad2(const Eigen::Quaterniond& q_nb) const {
  const double r = thrust_ratio();
  if (r <= 0.0 || !reference_known()) return 0.0;
  const Eigen::Vector3d ref = reference_ned_uT();
  const double h2 = ref.head<2>().squaredNorm();
  if (h2 < 1e-6) return 0.0;
  // The heading moves with the field's error across the horizontal field, over its magnitude.
  const Eigen::Vector3d across_ned = Eigen::Vector3d(-ref.y(), ref.x(), 0.0) / std::sqrt(h2);
  const Eigen::Vector3d across_b = q_nb.conjugate() * across_ned;
  return r * r * across_b.dot(p_uT2_ * across_b) / h2;
}

}  // namespace insd::ins
