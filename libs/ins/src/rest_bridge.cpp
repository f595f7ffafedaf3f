#include "insd/ins/rest_bridge.hpp"

#include <cmath>

#include "insd/navmath/atmosphere.hpp"

namespace insd::ins {

void RestBridge::integrate(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s) {
  const Eigen::Vector3d dtheta = (gyro_rad_s - gyro_bias_rad_s_) * dt_s;
  const double angle = dtheta.norm();
  if (angle > 0.0) q_free_ = (q_free_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta / angle))).normalized();
  const Eigen::Vector3d a_ned =
      q_free_ * (accel_m_s2 - accel_bias_m_s2_) + Eigen::Vector3d(0.0, 0.0, gravity_down_m_s2_) - rest_accel_ned_m_s2_;
  v_free_ += a_ned * dt_s;
  d_free_ += v_free_ * dt_s;
  t_s_ += dt_s;
}

void RestBridge::start_motion(const Step& s) {
  // The motion began up to kLookback_s before the rest let go: integrate those samples first, from
  // the attitude and biases the filter has now (the vehicle stood until then).
  q_free_ = s.q_nb;
  q_start_ = s.q_nb;
  gyro_bias_rad_s_ = s.gyro_bias_rad_s;
  accel_bias_m_s2_ = s.accel_bias_m_s2;
  gravity_down_m_s2_ = s.gravity_down_m_s2;
  v_free_.setZero();
  d_free_.setZero();
  t_s_ = 0.0;
  double back_s = 0.0;
  std::size_t k = 0;
  while (k < ring_n_ && back_s < kLookback_s) {  // how many of the newest span the lookback
    back_s += ring_dt_[(ring_next_ + kRing - 1 - k) % kRing];
    ++k;
  }
  // The rest before the lookback levels the strapdown: what it reads as acceleration while
  // standing (the tilt and the accelerometer bias across gravity, one pair the zero-velocity
  // updates hold only on average) is no motion, and taken off every sample.
  rest_accel_ned_m_s2_.setZero();
  const Eigen::Vector3d g_ned(0.0, 0.0, gravity_down_m_s2_);
  if (ring_n_ > k) {
    for (std::size_t j = k + 1; j <= ring_n_; ++j) {
      const std::size_t i = (ring_next_ + kRing - j) % kRing;
      rest_accel_ned_m_s2_ += q_free_ * (ring_accel_[i] - accel_bias_m_s2_) + g_ned;
    }
    rest_accel_ned_m_s2_ /= static_cast<double>(ring_n_ - k);
  }
  for (std::size_t j = k; j > 0; --j) {  // oldest first
    const std::size_t i = (ring_next_ + kRing - j) % kRing;
    integrate(ring_gyro_[i], ring_accel_[i], ring_dt_[i]);
  }
  local_start_m_ = s.local_ned_m;
  sd_start_m_ = s.local_var_m2.cwiseMax(0.0).cwiseSqrt();
  phase_ = Phase::kMoving;
}

bool RestBridge::step(const Step& s, Eigen::Vector3d& correction_ned_m) {
  if (!(s.dt_s > 0.0)) return false;
  switch (phase_) {
    case Phase::kIdle:
    case Phase::kRest:
      if (s.at_rest) {
        ring_gyro_[ring_next_] = s.gyro_rad_s;
        ring_accel_[ring_next_] = s.accel_m_s2;
        ring_dt_[ring_next_] = s.dt_s;
        ring_next_ = (ring_next_ + 1) % kRing;
        if (ring_n_ < kRing) ++ring_n_;
        phase_ = Phase::kRest;
        return false;
      }
      if (phase_ == Phase::kIdle) return false;  // no rest behind this motion: nothing to bridge
      start_motion(s);
      break;
    case Phase::kMoving:
    case Phase::kSettling:
      break;
  }
  integrate(s.gyro_rad_s, s.accel_m_s2, s.dt_s);
  if (t_s_ > kMaxMotion_s || q_start_.angularDistance(q_free_) > kMaxRotation_rad) {
    // Too long for the strapdown alone, or turned: the filter's velocity it is.
    phase_ = Phase::kIdle;
    ring_n_ = 0;
    return false;
  }
  if (!s.at_rest) {
    phase_ = Phase::kMoving;
    settle_s_ = 0.0;
    return false;
  }
  phase_ = Phase::kSettling;
  settle_s_ += s.dt_s;
  if (settle_s_ < kSettle_s) return false;
  // Stopped: the free-inertial velocity is its error; remove its expected share of the displacement.
  const double t = t_s_;
  const Eigen::Vector3d d_bridge = d_free_ - (3.0 / 8.0) * t * v_free_;
  const double bridge_sd = navmath::isa::kStandardGravity_m_s2 * arw_rad_sqrt_s_ * std::sqrt(std::pow(t, 5.0) / 320.0);
  const Eigen::Vector3d sd_local = s.local_var_m2.cwiseMax(0.0).cwiseSqrt() - sd_start_m_;
  const Eigen::Vector3d d_local = s.local_ned_m - local_start_m_;
  correction_ned_m.setZero();
  for (int i = 0; i < 2; ++i) {  // horizontal: the vertical has no tilt-driven error to bridge
    const double vl = sd_local[i] > 0.0 ? sd_local[i] * sd_local[i] : 0.0;
    const double vb = bridge_sd * bridge_sd;
    const double w = vl + vb > 0.0 ? vl / (vl + vb) : 0.0;
    correction_ned_m[i] = w * (d_bridge[i] - d_local[i]);
  }
  phase_ = Phase::kRest;
  ring_n_ = 0;
  return true;
}

}  // namespace insd::ins
