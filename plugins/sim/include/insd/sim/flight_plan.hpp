// The simulated multirotor's flight plan: a list of segments turned into smooth velocity and yaw
// references (the "what the pilot commands" half of the multirotor truth; multirotor_truth.hpp
// turns them into attitude, thrust and sensor readings).
//
// Velocities are given in the HEADING frame H (NED turned by the yaw psi about the down axis:
// x forward, y right, z down, level), so a sideways leg moves sideways whatever the heading, and
// the NED velocity is v_n = Rz(psi) v_h. Every change goes through the quintic smootherstep
// s(u) = 10u^3 - 15u^4 + 6u^5, whose first AND second derivatives vanish at both ends: velocity,
// acceleration and jerk are continuous, so the attitude (which follows the acceleration) and the
// body rates (which follow the jerk) are continuous too.
//
// Segment semantics (each sets the horizontal velocity it ramps to; vertical motion and yaw come
// from "pulses" that rise over ramp_s, hold, and fall over ramp_s inside the segment, so a pulse
// of peak c changes its quantity by exactly c (duration - ramp)):
//   takeoff: climb height_m from the ground (horizontal velocity ramps to 0).
//   hover:   horizontal velocity ramps to 0, height held.
//   yaw:     a yaw spin of yaw_deg in hover.
//   leg:     ramp to forward_m_s / right_m_s (heading frame; negative = backwards / left), with an
//            optional height change climb_m (+ up) and yaw_rate_deg_s (a turn while moving).
//   land:    descend from the current height to the ground (horizontal velocity ramps to 0).
// The motors run from the start of the first takeoff to the end of the last land; before and
// after, the vehicle sits on the ground with the motors stopped.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace insd::sim {

enum class FlightKind { kTakeoff, kHover, kYaw, kLeg, kLand };

struct FlightSegment {
  FlightKind kind = FlightKind::kHover;
  double duration_s = 0.0;
  double height_m = 0.0;         // takeoff: height to climb to; land: the landing ground's height
                                 // above the take-off point (0: back on the pad)
  double yaw_rad = 0.0;          // yaw: the spin's angle (+ = clockwise from above)
  double forward_m_s = 0.0;      // leg, heading frame
  double right_m_s = 0.0;        // leg, heading frame
  double climb_m = 0.0;          // leg: height change (+ = up)
  double yaw_rate_rad_s = 0.0;   // leg: peak yaw rate of a turn while moving
};

// The references at one instant, in the heading frame (z down) and as yaw Euler rates.
struct FlightRef {
  Eigen::Vector3d v_h_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_h_m_s2 = Eigen::Vector3d::Zero();   // d(v_h)/dt
  Eigen::Vector3d j_h_m_s3 = Eigen::Vector3d::Zero();   // d2(v_h)/dt2
  double yaw_rate_rad_s = 0.0;
  double yaw_accel_rad_s2 = 0.0;
  bool motors_on = false;
  double ground_m = 0.0;  // the ground's height under the vehicle above the take-off point
};

class FlightPlan {
 public:
  // Fails (false with a reason) on an empty plan, a non-positive duration, a land from no higher
  // than the ground it lands on, a height that would go below the ground, or a flight that ends
  // in the air.
  bool build(const std::vector<FlightSegment>& segments, double max_accel_m_s2, double ramp_s,
             std::string& error);

  // References at t_s since the start; after the last segment the last segment's end holds.
  FlightRef at(double t_s) const;
  double duration_s() const { return duration_s_; }
  std::size_t size() const { return phases_.size(); }

 private:
  struct Phase {
    double t0_s = 0.0, duration_s = 0.0;
    Eigen::Vector2d v0_m_s = Eigen::Vector2d::Zero(), v1_m_s = Eigen::Vector2d::Zero();
    double speed_ramp_s = 0.0, pulse_ramp_s = 0.0;
    double climb_rate_m_s = 0.0;  // peak of the vertical pulse, + = up
    double yaw_rate_rad_s = 0.0;  // peak of the yaw pulse
    bool motors_on = false;
    double ground_m = 0.0;  // the take-off point's until the last landing, then the landing's
  };
  static FlightRef eval(const Phase& p, double local_s);

  std::vector<Phase> phases_;
  double duration_s_ = 0.0;
};

// Quintic smootherstep and its first two derivatives on [0, 1] (clamped outside).
double smootherstep(double u);
double smootherstep_slope(double u);
double smootherstep_curvature(double u);

}  // namespace insd::sim
