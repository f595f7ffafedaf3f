#include "insd/ins/local_position.hpp"

#include <algorithm>

namespace insd::ins {

void LocalPosition::step(const Step& s) {
  if (!s.velocity_known) return;  // holds (also through a realignment after a failover)
  started_ = true;
  if (s.absolute_known && !anchored_) {
    anchor_ned_m_ = s.abs_ned_m - ned_m_;
    anchored_ = true;
  }
  // At rest the vehicle does not move: whatever the filter's velocity still carries (a GNSS
  // correction's share) is not motion.
  const bool still = s.at_rest || (s.imu_quiet && s.v_ned_m_s.norm() < kStillSpeed_m_s);
  if (still || !(s.dt_s > 0.0)) return;
  ned_m_ += s.v_ned_m_s * s.dt_s;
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
