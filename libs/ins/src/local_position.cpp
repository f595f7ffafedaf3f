#include "insd/ins/local_position.hpp"

#include <algorithm>

namespace insd::ins {

namespace {
// The share of a pending offset taken in over one step of dt_s, so that it arrives over kCatchUp_s
// without a step; what is taken leaves `pending`.
Eigen::Vector3d take_in(Eigen::Vector3d& pending, double dt_s, double catch_up_s) {
  const Eigen::Vector3d taken = std::min(1.0, dt_s / catch_up_s) * pending;
  pending -= taken;
  return taken;
}
}  // namespace

void LocalPosition::step(const Step& s) {
  if (!s.velocity_known) return;  // holds (also through a realignment after a failover)
  started_ = true;
  if (s.absolute_known && !anchored_) {
    anchor_ned_m_ = s.abs_ned_m - ned_m_;
    anchored_ = true;
  }
  // At rest the vehicle does not move: whatever the filter's velocity still carries (a GNSS
  // correction's share) is not motion. Once the estimator has found a rest it stays one until
  // the velocity shows motion: after a stop the IMU's mean specific force settles for a second or
  // two, and each time it moves past where the rest began the rest tests start again, while the
  // velocity that the stop left in the filter (the receiver's noise, centimetres per second) is
  // not motion either.
  const bool slow = s.v_ned_m_s.norm() < kStillSpeed_m_s;
  rest_held_ = s.at_rest || (rest_held_ && slow);
  const bool still = rest_held_ || (s.imu_quiet && slow);
  if (!(s.dt_s > 0.0)) return;
  // A motion from rest to rest is the strapdown's between its two zero velocities (rest_bridge.hpp):
  // its correction is taken in over kCatchUp_s, at rest too (it arrives just after the stop).
  Eigen::Vector3d bridged = Eigen::Vector3d::Zero();
  if (bridge_.step({s.dt_s, s.gyro_rad_s, s.accel_m_s2, s.q_nb, s.gyro_bias_rad_s, s.accel_bias_m_s2,
                    s.gravity_down_m_s2, rest_held_, ned_m_ + catch_up_m_ + bridged_m_, var_m2_},
                   bridged)) {
    bridged_m_ += bridged;
  }
  ned_m_ += take_in(bridged_m_, s.dt_s, kCatchUp_s);
  // A motion from a rest is slower than kStillSpeed_m_s for its first few tenths of a second, and
  // taken for still there: what the velocity moved then is kept aside (for kSlowStart_s at most,
  // so a long still stretch leaves nothing) and, once the velocity shows the motion, taken in
  // over kCatchUp_s (no step). A rest of the estimator's says it was no motion.
  if (still && !s.at_rest) {
    if (slow_s_ > kSlowStart_s) {  // too long to be a start: begin again
      slow_start_m_.setZero();
      slow_s_ = 0.0;
    }
    slow_start_m_ += s.v_ned_m_s * s.dt_s;
    slow_s_ += s.dt_s;
    return;
  }
  slow_s_ = 0.0;
  if (s.at_rest) slow_start_m_.setZero();
  if (still) return;
  catch_up_m_ += slow_start_m_;
  slow_start_m_.setZero();
  ned_m_ += s.v_ned_m_s * s.dt_s + take_in(catch_up_m_, s.dt_s, kCatchUp_s);
  const Eigen::Vector3d sd = var_m2_.cwiseSqrt() + s.vel_var_m2_s2.cwiseMax(0.0).cwiseSqrt() * s.dt_s;
  var_m2_ = sd.cwiseProduct(sd);
  if (!s.absolute_known) return;
  // The pull corrects the local position's own drift, so per axis it leans on the absolute
  // position only as far as that drift can have grown against the absolute's error,
  // var / (var + absolute var), and, the absolute error being no white noise (a receiver wanders
  // over minutes), at most once per pull time. A short drive from a rest has drifted millimetres
  // where the absolute position is metres off: it is not pulled through it (at a flat dt / tau it
  // was, by 2 % of the receiver's wander in a 5 s drive: 4-6 cm of a 1 m one).
  const double rate = std::min(1.0, s.dt_s / pull_time_s_);
  for (int i = 0; i < 3; ++i) {
    const double var_abs = std::max(0.0, s.abs_var_m2[i]);
    const double total = var_m2_[i] + var_abs;
    const double a = total > 0.0 ? rate * var_m2_[i] / total : rate;
    ned_m_[i] += a * (s.abs_ned_m[i] - anchor_ned_m_[i] - ned_m_[i]);
    var_m2_[i] = (1.0 - a) * (1.0 - a) * var_m2_[i] + a * a * var_abs;
  }
}

}  // namespace insd::ins
