#include "insd/ins/in_motion_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "insd/ins/strapdown.hpp"

namespace insd::ins {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {
constexpr double kNsToS = 1e-9;
}  // namespace

void InMotionAlignment::mark(std::int64_t t_ns, const Vector2d& v_ne_m_s,
                             const navmath::wgs84::Geodetic& antenna, bool has_alt,
                             double var_h_m2, double var_v_m2) {
  marks_[static_cast<std::size_t>(next_mark_)] = {t_ns,    v_ne_m_s, f_integral_, f_time_s_,
                                                  antenna, has_alt,  var_h_m2,    var_v_m2};
  next_mark_ = (next_mark_ + 1) % kMarks;
  n_marks_ = std::min(n_marks_ + 1, kMarks);
}

bool InMotionAlignment::solve(std::int64_t t_ns, const Vector2d& v_ne, double min_speed_m_s,
                              const Vector3d& accel_bias_m_s2, Solution& out) const {
  constexpr double kBaseline_s = 1.0, kMinBaseline_s = 0.3;
  if (v_ne.norm() < min_speed_m_s) return false;
  const VelocityMark* best = nullptr;
  double best_dt = 0.0;
  for (int i = 0; i < n_marks_; ++i) {
    const VelocityMark& m = marks_[static_cast<std::size_t>(i)];
    const double dt = static_cast<double>(t_ns - m.t_ns) * kNsToS;
    if (dt >= kMinBaseline_s && dt <= kBaseline_s + 0.05 && dt > best_dt) {
      best = &m;
      best_dt = dt;
    }
  }
  if (best == nullptr || f_time_s_ - best->f_time_s <= 0.0) return false;
  const Vector2d dv = v_ne - best->v_ne;
  out.accel_ned_m_s2 = Vector3d(dv.x() / best_dt, dv.y() / best_dt, 0.0);
  const Vector3d f_mean = (f_integral_ - best->f_integral) / (f_time_s_ - best->f_time_s);
  out.yaw_rad = std::atan2(v_ne.y(), v_ne.x());  // heading = course (no sideslip)
  out.level = level_in_motion(f_mean - accel_bias_m_s2, out.accel_ned_m_s2, out.yaw_rad);
  return true;
}

InMotionAlignment::AveragedFix InMotionAlignment::average_recent(const Fix& fix,
                                                                 const Vector2d& v_ne,
                                                                 double vel_noise_m_s) const {
  // A second of fixes: long enough to average GNSS noise, short enough that the trapezoid's
  // error under changing acceleration (jerk x dt^3 / 12) stays centimetres.
  constexpr double kWindow_s = 1.05;
  // GGA/RMC give no vertical velocity: a ground vehicle's climb over that second is its grade
  // times its speed, a few tenths of a m/s; counted as noise on the older altitudes.
  constexpr double kUnknownClimb_m_s = 0.5;
  const navmath::wgs84::Geodetic& ant = fix.antenna;
  const bool has_alt = fix.has_alt;
  NavSolution ref;
  ref.lat_rad = ant.lat_rad;
  ref.lon_rad = ant.lon_rad;
  ref.alt_m = ant.alt_m;
  double w_h = 1.0 / fix.var_h_m2, w_v = has_alt ? 1.0 / fix.var_v_m2 : 0.0;
  Vector2d sum_h = Vector2d::Zero();
  double sum_v = 0.0;
  for (int i = 0; i < n_marks_; ++i) {
    const VelocityMark& m = marks_[static_cast<std::size_t>(i)];
    const double dt = static_cast<double>(fix.t_ns - m.t_ns) * kNsToS;
    if (!(dt > 0.0 && dt <= kWindow_s)) continue;
    const Vector3d d = local_offset_ned(ref, m.antenna.lat_rad, m.antenna.lon_rad,
                                        m.has_alt ? m.antenna.alt_m : ant.alt_m);
    const Vector2d moved = d.head<2>() + 0.5 * (m.v_ne + v_ne) * dt;
    const double sv_dt = vel_noise_m_s * dt;
    const double w = 1.0 / (m.var_h_m2 + sv_dt * sv_dt);
    sum_h += w * moved;
    w_h += w;
    if (has_alt && m.has_alt) {
      const double climb = kUnknownClimb_m_s * dt;
      const double wv = 1.0 / (m.var_v_m2 + climb * climb);
      sum_v += wv * d.z();
      w_v += wv;
    }
  }
  NavSolution mean = ref;
  displace(mean, Vector3d(sum_h.x() / w_h, sum_h.y() / w_h, has_alt ? sum_v / w_v : 0.0));
  AveragedFix out;
  out.antenna = {mean.lat_rad, mean.lon_rad, mean.alt_m};
  out.var_h_m2 = 1.0 / w_h;
  out.var_v_m2 = (has_alt ? 1.0 / w_v : fix.var_v_m2) + fix.geoid_var_m2;
  return out;
}

}  // namespace insd::ins
