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
  const double a = std::min(1.0, s.dt_s / pull_time_s_);
  ned_m_ += a * (s.abs_ned_m - anchor_ned_m_ - ned_m_);
  var_m2_ = (1.0 - a) * (1.0 - a) * var_m2_ + a * a * s.abs_var_m2;
}

}  // namespace insd::ins
