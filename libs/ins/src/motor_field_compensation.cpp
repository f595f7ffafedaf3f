#include "insd/ins/motor_field_compensation.hpp"

#include <algorithm>
#include <cmath>

namespace insd::ins {

namespace {

// The rest reference is a running mean over this many samples at most (a later rest, after a
// landing, refreshes it), and is trusted after this many.
constexpr int kRestMeanSamples = 500;
constexpr int kRestTrustedSamples = 50;
// The proxy's error: the fast low-pass against one ten times slower, its square averaged over 5 s.
constexpr double kSlowThrustTau_s = 1.0;
constexpr double kDeviationTau_s = 5.0;

}  // namespace

void MotorFieldCompensation::configure(double thrust_tau_s) {
  thrust_tau_s_ = thrust_tau_s;
  reset();
}

void MotorFieldCompensation::reset() {
  thrust_.reset();
  thrust_slow_.reset();
  deviation_var_ = 0.0;
  at_rest_ = true;
  rest_ref_ned_uT_.setZero();
  rest_norm_uT_ = 0.0;
  rest_samples_ = 0;
  have_rest_ref_ = false;
}

void MotorFieldCompensation::observe_thrust(double dt_s, const Eigen::Vector3d& accel_b_m_s2, bool at_rest,
                                            double g_m_s2) {
  at_rest_ = at_rest;
  thrust_.update(accel_b_m_s2.z(), g_m_s2, dt_s, thrust_tau_s_);
  thrust_slow_.update(accel_b_m_s2.z(), g_m_s2, dt_s, kSlowThrustTau_s);
  if (dt_s > 0.0) {
    const double d = thrust_.value() - thrust_slow_.value();
    deviation_var_ += dt_s / (kDeviationTau_s + dt_s) * (d * d - deviation_var_);
  }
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
  rest_norm_uT_ += (mag_b_uT.norm() - rest_norm_uT_) / static_cast<double>(rest_samples_);
  have_rest_ref_ = rest_samples_ >= kRestTrustedSamples;
}

void MotorFieldCompensation::set_site_reference(const Eigen::Vector3d& field_ned_uT) {
  have_site_ref_ = field_ned_uT.allFinite() && field_ned_uT.norm() > 1.0;
  site_ref_ned_uT_ = have_site_ref_ ? field_ned_uT : Eigen::Vector3d::Zero();
}

Eigen::Vector3d MotorFieldCompensation::reference_ned_uT() const {
  if (have_site_ref_) return have_rest_ref_ ? (site_ref_ned_uT_.normalized() * rest_norm_uT_).eval() : site_ref_ned_uT_;
  return have_rest_ref_ ? rest_ref_ned_uT_ : Eigen::Vector3d::Zero();
}

}  // namespace insd::ins
