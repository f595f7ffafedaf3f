#include "insd/attitude/complementary_filter.hpp"

#include <algorithm>
#include <cmath>

#include "insd/attitude/alignment.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::attitude {

namespace {

// Linear fade: 1 at x = 0, 0 at x >= limit.
double fade(double x, double limit) { return std::clamp(1.0 - x / limit, 0.0, 1.0); }

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

ComplementaryFilter::ComplementaryFilter(const ComplementaryParams& params)
    : params_(params), rest_(params.rest) {}

void ComplementaryFilter::reset() {
  state_ = ComplementaryState{};
  rest_.reset();
}

void ComplementaryFilter::reset_to(const Eigen::Quaterniond& q_nb,
                                   const Eigen::Vector3d& gyro_bias_rad_s) {
  reset();
  state_.q_nb = q_nb.normalized();
  state_.gyro_bias_rad_s = gyro_bias_rad_s;
  state_.health.initialising = false;
  state_.health.heading_initialised = true;
}

void ComplementaryFilter::set_state(const ComplementaryState& s) {
  state_ = s;
  rest_.restore(s.rest);
}

void ComplementaryFilter::update_imu(const Eigen::Vector3d& gyro_rad_s,
                                     const Eigen::Vector3d& accel_m_s2, double dt_s) {
  if (!finite(gyro_rad_s) || !finite(accel_m_s2) || !(dt_s > 0.0)) return;
  const bool rest = rest_.update(gyro_rad_s, state_.gyro_bias_rad_s, accel_m_s2, dt_s);
  state_.rest = rest_.state();
  state_.health.at_rest = rest;
  if (rest) {
    // At rest the low-passed gyro reads only its bias.
    const double k = std::clamp(dt_s / params_.bias_tau_rest_s, 0.0, 1.0);
    state_.gyro_bias_rad_s += k * (rest_.gyro_lp_rad_s() - state_.gyro_bias_rad_s);
  }
  update_gyro(gyro_rad_s, dt_s);
  update_accel(accel_m_s2, dt_s);
}

void ComplementaryFilter::update_gyro(const Eigen::Vector3d& gyro_rad_s, double dt_s) {
  if (!finite(gyro_rad_s) || !(dt_s > 0.0)) return;
  state_.rate_rad_s = gyro_rad_s - state_.gyro_bias_rad_s;
  if (state_.health.initialising) return;
  state_.q_nb = (state_.q_nb * navmath::quat_exp(state_.rate_rad_s * dt_s)).normalized();
}

void ComplementaryFilter::update_accel(const Eigen::Vector3d& accel_m_s2, double dt_s) {
  auto& h = state_.health;
  const double f_norm = accel_m_s2.norm();
  if (!finite(accel_m_s2) || !(f_norm > 1e-3) || !(dt_s > 0.0)) return;
  if (h.initialising) {
    state_.q_nb = align_from_accel(accel_m_s2);
    h.initialising = false;
    return;
  }
  const double weight = fade(std::abs(f_norm - params_.gravity_m_s2), params_.accel_fade_m_s2) *
                        fade(state_.rate_rad_s.norm(), params_.rate_fade_rad_s);
  h.accel_weight = weight;
  h.accel_rejected = weight <= 0.0;
  h.accel_down_weighted = weight > 0.0 && weight < 0.999;
  if (h.accel_rejected) return;

  // The rotation (world side, horizontal axis) that turns the measured specific force to "up".
  const Eigen::Vector3d f_n = state_.q_nb * (accel_m_s2 / f_norm);
  const Eigen::Vector3d up_n(0.0, 0.0, -1.0);
  const Eigen::Vector3d axis = f_n.cross(up_n);
  const double angle = std::atan2(axis.norm(), f_n.dot(up_n));
  if (axis.norm() < 1e-12) return;
  const Eigen::Vector3d error_n = angle * axis.normalized();
  const double k = std::clamp(weight * dt_s / params_.tau_accel_s, 0.0, 1.0);
  state_.q_nb = (navmath::quat_exp(k * error_n) * state_.q_nb).normalized();
  // Integral action: a persistent tilt error is a gyro bias about the horizontal axes.
  const double ki = weight * dt_s / (params_.tau_accel_s * params_.bias_tau_motion_s);
  state_.gyro_bias_rad_s -= ki * (state_.q_nb.conjugate() * error_n);
  state_.gyro_bias_rad_s =
      state_.gyro_bias_rad_s.cwiseMax(-params_.bias_max_rad_s).cwiseMin(params_.bias_max_rad_s);
}

void ComplementaryFilter::update_mag(const Eigen::Vector3d& mag_uT, double dt_s) {
  auto& h = state_.health;
  if (!finite(mag_uT) || !(mag_uT.norm() > 1e-6) || !(dt_s > 0.0) || h.initialising) return;
  const Eigen::Vector3d m_n = state_.q_nb * mag_uT;
  const double norm = m_n.norm();
  const double dip = std::atan2(m_n.z(), std::hypot(m_n.x(), m_n.y()));
  const double heading = field_heading_rad(state_.q_nb, mag_uT);
  if (!std::isfinite(heading)) {
    h.mag_rejected = true;
    return;
  }
  if (!h.heading_initialised || !state_.mag_ref_valid) {
    state_.q_nb = rotate_about_down(state_.q_nb, params_.declination_rad - heading);
    state_.mag_ref_norm_uT = norm;
    state_.mag_ref_dip_rad = dip;
    state_.mag_ref_valid = true;
    state_.mag_disturbed_s = 0.0;
    h.heading_initialised = true;
    h.mag_rejected = false;
    h.mag_disturbed = false;
    return;
  }
  h.mag_norm_ratio = norm / state_.mag_ref_norm_uT;
  h.mag_disturbed = std::abs(h.mag_norm_ratio - 1.0) > params_.mag_norm_tol ||
                    std::abs(dip - state_.mag_ref_dip_rad) > params_.mag_dip_tol_rad;
  if (h.mag_disturbed) {
    state_.mag_disturbed_s += dt_s;
    h.mag_rejected = true;
    // A field that stays "disturbed" this long is the new normal (moved to another room, a
    // magnet fixed to the body): accept it as the reference rather than drift forever.
    if (state_.mag_disturbed_s > params_.mag_reject_max_s) {
      state_.mag_ref_norm_uT = norm;
      state_.mag_ref_dip_rad = dip;
      state_.mag_disturbed_s = 0.0;
    }
    return;
  }
  state_.mag_disturbed_s = 0.0;
  h.mag_rejected = false;
  const double k_ref = std::clamp(dt_s / params_.mag_ref_tau_s, 0.0, 1.0);
  state_.mag_ref_norm_uT += k_ref * (norm - state_.mag_ref_norm_uT);
  state_.mag_ref_dip_rad += k_ref * (dip - state_.mag_ref_dip_rad);

  const double error = navmath::wrap_pi(params_.declination_rad - heading);
  const double k = std::clamp(dt_s / params_.tau_mag_s, 0.0, 1.0);
  state_.q_nb = rotate_about_down(state_.q_nb, k * error);
  const Eigen::Vector3d error_n(0.0, 0.0, error);
  const double ki = dt_s / (params_.tau_mag_s * params_.bias_tau_motion_s);
  state_.gyro_bias_rad_s -= ki * (state_.q_nb.conjugate() * error_n);
  state_.gyro_bias_rad_s =
      state_.gyro_bias_rad_s.cwiseMax(-params_.bias_max_rad_s).cwiseMin(params_.bias_max_rad_s);
}

}  // namespace insd::attitude
