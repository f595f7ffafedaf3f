// The simulated robot's course: a looped list of segments turned into smooth motion profiles.
//
// The seed's robot is a six-wheeled skid-steer ground vehicle, so the course is described in the
// terms a driver uses (drive straight, turn, climb a slope, stop) and evaluated as smooth
// functions of time: speed along the body x axis, pitch (the ground's grade, roll stays 0) and yaw
// rate. Every change goes through a smoothstep ramp h(u) = 3u^2 - 2u^3, whose slope is zero at both
// ends, so velocity, attitude *and* their rates are continuous: no step in acceleration or angular
// rate ever reaches the simulated accelerometer or gyro.
//
// Segment semantics (each is self-contained, so any order is sensible):
//   straight: ramp the speed to speed_m_s (if given, else keep it), level, no turn.
//   turn:     yaw rate ramps 0 -> yaw_rate -> 0 inside the segment; heading changes by
//             yaw_rate * (duration - ramp). Speed as for straight (0 = turn in place).
//   slope:    pitch ramps 0 -> pitch -> 0 inside the segment (a hill's up or down side).
//   stop:     ramp the speed to 0.
// Speed ramps last max(ramp_s, 1.5 |dv| / max_accel) so the peak acceleration stays below
// max_accel; every ramp is clipped to its segment (attitude ramps to half of it).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace insd::sim {

enum class SegmentKind { kStraight, kTurn, kSlope, kStop };

struct Segment {
  SegmentKind kind = SegmentKind::kStop;
  double duration_s = 0.0;
  double speed_m_s = -1.0;     // < 0: keep the current speed
  double yaw_rate_rad_s = 0.0; // turn only; positive = clockwise seen from above (NED yaw)
  double pitch_rad = 0.0;      // slope only; positive = nose up (climbing)
};

// The course's commanded motion at one instant.
struct Profile {
  double speed_m_s = 0.0;       // along body x (forward)
  double accel_m_s2 = 0.0;      // d(speed)/dt
  double pitch_rad = 0.0;
  double pitch_rate_rad_s = 0.0;
  double yaw_rate_rad_s = 0.0;  // d(yaw)/dt (Euler rate, not body rate)
};

class Course {
 public:
  // Fails (returns false with a reason) on an empty course or a zero total duration.
  bool build(const std::vector<Segment>& segments, double max_accel_m_s2, double ramp_s,
             std::string& error);

  // Motion at time t_s since the start (t_s >= 0); the course repeats after period_s().
  Profile at(double t_s) const;
  double period_s() const { return period_s_; }
  std::size_t size() const { return first_.size(); }

 private:
  struct Phase {
    double t0_s = 0.0, duration_s = 0.0;
    double v0_m_s = 0.0, v1_m_s = 0.0, speed_ramp_s = 0.0;
    double att_ramp_s = 0.0;
    double yaw_rate_rad_s = 0.0, pitch_rad = 0.0;
  };
  static std::vector<Phase> plan(const std::vector<Segment>& segments, double v_start_m_s,
                                 double max_accel_m_s2, double ramp_s);
  static Profile eval(const Phase& p, double local_s);

  // The first pass starts at rest; later passes start at the speed the course ends with.
  std::vector<Phase> first_, repeat_;
  double period_s_ = 0.0;
};

// Smoothstep and its derivative on [0, 1] (clamped outside).
double smoothstep(double u);
double smoothstep_slope(double u);

}  // namespace insd::sim
