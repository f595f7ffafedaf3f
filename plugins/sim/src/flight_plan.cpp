#include "insd/sim/flight_plan.hpp"

#include <algorithm>
#include <cmath>

namespace insd::sim {

double smootherstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

double smootherstep_slope(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 30.0 * u * u * (1.0 - u) * (1.0 - u);
}

double smootherstep_curvature(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
}

namespace {

constexpr double kPeakSlope = 1.875;  // max of smootherstep_slope, at u = 1/2

// A pulse's shape g(s) (0 -> 1 over tau, hold, 1 -> 0 over the last tau) and its derivatives.
void pulse(double s, double duration, double tau, double& g, double& g1, double& g2) {
  g = 1.0, g1 = 0.0, g2 = 0.0;
  if (s < tau) {
    const double u = s / tau;
    g = smootherstep(u);
    g1 = smootherstep_slope(u) / tau;
    g2 = smootherstep_curvature(u) / (tau * tau);
  } else if (s > duration - tau) {
    const double u = (s - (duration - tau)) / tau;
    g = 1.0 - smootherstep(u);
    g1 = -smootherstep_slope(u) / tau;
    g2 = -smootherstep_curvature(u) / (tau * tau);
  }
}

}  // namespace

bool FlightPlan::build(const std::vector<FlightSegment>& segments, double max_accel_m_s2,
                       double ramp_s, std::string& error) {
  if (segments.empty()) {
    error = "the flight has no segments";
    return false;
  }
  if (!(max_accel_m_s2 > 0.0) || !(ramp_s > 0.0)) {
    error = "max_accel_m_s2 and ramp_s must be positive";
    return false;
  }
  // Motors run from the first takeoff to the last land.
  std::size_t first_takeoff = segments.size(), last_land = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].kind == FlightKind::kTakeoff && first_takeoff == segments.size()) first_takeoff = i;
    if (segments[i].kind == FlightKind::kLand) last_land = i;
  }
  phases_.clear();
  double t = 0.0, height = 0.0, ground = 0.0;
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const FlightSegment& s = segments[i];
    const std::string where = "flight[" + std::to_string(i) + "]: ";
    if (!(s.duration_s > 0.0)) {
      error = where + "needs a positive duration_s";
      return false;
    }
    Phase p;
    p.t0_s = t;
    p.duration_s = s.duration_s;
    p.v0_m_s = v;
    p.v1_m_s = s.kind == FlightKind::kLeg ? Eigen::Vector2d(s.forward_m_s, s.right_m_s)
                                          : Eigen::Vector2d::Zero();
    const double needed_s = kPeakSlope * (p.v1_m_s - p.v0_m_s).norm() / max_accel_m_s2;
    p.speed_ramp_s = std::min(std::max(ramp_s, needed_s), s.duration_s);
    p.pulse_ramp_s = std::min(ramp_s, 0.5 * s.duration_s);
    const double hold_s = s.duration_s - p.pulse_ramp_s;  // a pulse of peak c moves c * hold_s
    double dh = 0.0;
    switch (s.kind) {
      case FlightKind::kTakeoff: dh = s.height_m; break;
      case FlightKind::kLeg:
        dh = s.climb_m;
        p.yaw_rate_rad_s = s.yaw_rate_rad_s;
        break;
      case FlightKind::kYaw: p.yaw_rate_rad_s = s.yaw_rad / hold_s; break;
      case FlightKind::kLand:
        if (!(height > s.height_m)) {
          error = where + "land, but the vehicle is not above the ground it lands on (height_m)";
          return false;
        }
        ground = s.height_m;
        dh = ground - height;
        break;
      case FlightKind::kHover: break;
    }
    p.climb_rate_m_s = dh / hold_s;
    height += dh;
    if (s.kind == FlightKind::kLand) height = ground;  // exactly on the ground, no rounding left
    p.ground_m = ground;
    if (height < std::min(0.0, ground) - 1e-9) {
      error = where + "would fly below the ground";
      return false;
    }
    p.motors_on = i >= first_takeoff && i <= last_land && first_takeoff < segments.size();
    if (!p.motors_on && (height > ground || dh != 0.0)) {
      error = where + "in the air with the motors off: a flight ends on the ground, with land";
      return false;
    }
    if (!p.motors_on && p.v1_m_s.norm() > 0.0) {
      error = where + "moves on the ground with the motors off: a flight starts with takeoff";
      return false;
    }
    phases_.push_back(p);
    t += s.duration_s;
    v = p.v1_m_s;
  }
  if (height > ground + 1e-9 || v.norm() > 0.0) {
    error = "the flight must end on the ground and at rest (last moving segment: land)";
    return false;
  }
  duration_s_ = t;
  return true;
}

FlightRef FlightPlan::eval(const Phase& p, double s) {
  FlightRef r;
  r.motors_on = p.motors_on;
  r.ground_m = p.ground_m;
  const Eigen::Vector2d dv = p.v1_m_s - p.v0_m_s;
  Eigen::Vector2d v = p.v1_m_s, a = Eigen::Vector2d::Zero(), j = Eigen::Vector2d::Zero();
  if (s < p.speed_ramp_s) {
    const double T = p.speed_ramp_s, u = s / T;
    v = p.v0_m_s + dv * smootherstep(u);
    a = dv * smootherstep_slope(u) / T;
    j = dv * smootherstep_curvature(u) / (T * T);
  }
  double g, g1, g2;
  pulse(s, p.duration_s, p.pulse_ramp_s, g, g1, g2);
  // The heading frame's z is down: a climb is a negative vertical velocity.
  r.v_h_m_s = {v.x(), v.y(), -p.climb_rate_m_s * g};
  r.a_h_m_s2 = {a.x(), a.y(), -p.climb_rate_m_s * g1};
  r.j_h_m_s3 = {j.x(), j.y(), -p.climb_rate_m_s * g2};
  r.yaw_rate_rad_s = p.yaw_rate_rad_s * g;
  r.yaw_accel_rad_s2 = p.yaw_rate_rad_s * g1;
  return r;
}

FlightRef FlightPlan::at(double t_s) const {
  const Phase* p = &phases_.back();
  for (const Phase& candidate : phases_) {
    if (t_s < candidate.t0_s + candidate.duration_s) {
      p = &candidate;
      break;
    }
  }
  return eval(*p, std::clamp(t_s - p->t0_s, 0.0, p->duration_s));
}

}  // namespace insd::sim
