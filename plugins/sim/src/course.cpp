#include "insd/sim/course.hpp"

#include <algorithm>
#include <cmath>

namespace insd::sim {

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

double smoothstep_slope(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 6.0 * u * (1.0 - u);
}

std::vector<Course::Phase> Course::plan(const std::vector<Segment>& segments, double v_start_m_s,
                                        double max_accel_m_s2, double ramp_s) {
  std::vector<Phase> phases;
  phases.reserve(segments.size());
  double t = 0.0, v = v_start_m_s;
  for (const Segment& s : segments) {
    Phase p;
    p.t0_s = t;
    p.duration_s = s.duration_s;
    p.v0_m_s = v;
    p.v1_m_s = s.kind == SegmentKind::kStop ? 0.0 : (s.speed_m_s >= 0.0 ? s.speed_m_s : v);
    // smoothstep's peak slope is 1.5, so this ramp keeps |accel| <= max_accel.
    const double needed_s = 1.5 * std::abs(p.v1_m_s - p.v0_m_s) / max_accel_m_s2;
    p.speed_ramp_s = std::min(std::max(ramp_s, needed_s), s.duration_s);
    p.att_ramp_s = std::min(ramp_s, 0.5 * s.duration_s);
    if (s.kind == SegmentKind::kTurn) p.yaw_rate_rad_s = s.yaw_rate_rad_s;
    if (s.kind == SegmentKind::kSlope) p.pitch_rad = s.pitch_rad;
    phases.push_back(p);
    t += s.duration_s;
    v = p.v1_m_s;
  }
  return phases;
}

bool Course::build(const std::vector<Segment>& segments, double max_accel_m_s2, double ramp_s,
                   std::string& error) {
  if (segments.empty()) {
    error = "the course has no segments";
    return false;
  }
  if (!(max_accel_m_s2 > 0.0) || !(ramp_s > 0.0)) {
    error = "max_accel_m_s2 and ramp_s must be positive";
    return false;
  }
  double total = 0.0;
  for (const Segment& s : segments) {
    if (!(s.duration_s > 0.0)) {
      error = "every course segment needs a positive duration_s";
      return false;
    }
    total += s.duration_s;
  }
  first_ = plan(segments, 0.0, max_accel_m_s2, ramp_s);
  repeat_ = plan(segments, first_.back().v1_m_s, max_accel_m_s2, ramp_s);
  period_s_ = total;
  return true;
}

Profile Course::eval(const Phase& p, double s) {
  Profile out;
  if (s < p.speed_ramp_s) {
    const double u = s / p.speed_ramp_s;
    const double dv = p.v1_m_s - p.v0_m_s;
    out.speed_m_s = p.v0_m_s + dv * smoothstep(u);
    out.accel_m_s2 = dv * smoothstep_slope(u) / p.speed_ramp_s;
  } else {
    out.speed_m_s = p.v1_m_s;
  }
  // Attitude shape: up over the first ramp, hold, down over the last ramp.
  double g = 1.0, g_dot = 0.0;
  const double tau = p.att_ramp_s;
  if (s < tau) {
    g = smoothstep(s / tau);
    g_dot = smoothstep_slope(s / tau) / tau;
  } else if (s > p.duration_s - tau) {
    const double u = (s - (p.duration_s - tau)) / tau;
    g = 1.0 - smoothstep(u);
    g_dot = -smoothstep_slope(u) / tau;
  }
  out.yaw_rate_rad_s = p.yaw_rate_rad_s * g;
  out.pitch_rad = p.pitch_rad * g;
  out.pitch_rate_rad_s = p.pitch_rad * g_dot;
  return out;
}

Profile Course::at(double t_s) const {
  const std::vector<Phase>* phases = &first_;
  double local = t_s;
  if (t_s >= period_s_) {
    phases = &repeat_;
    local = std::fmod(t_s, period_s_);
  }
  // Few segments: a linear scan is cheaper than anything cleverer and never allocates.
  const Phase* p = &phases->back();
  for (const Phase& candidate : *phases) {
    if (local < candidate.t0_s + candidate.duration_s) {
      p = &candidate;
      break;
    }
  }
  return eval(*p, std::min(local - p->t0_s, p->duration_s));
}

}  // namespace insd::sim
