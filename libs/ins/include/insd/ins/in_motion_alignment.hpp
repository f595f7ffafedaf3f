// In-motion alignment: roll, pitch and heading of a vehicle that is moving from the start, from
// GNSS velocities and the specific force integrated between them, and the first position as the
// average of the last second's fixes.
//
// The velocity change since a fix about a second ago gives the mean acceleration over ground
// (two fixes 0.2 s apart would turn 0.05 m/s of velocity noise into 2 deg of tilt); the specific
// force integrated over the same interval carries gravity plus that acceleration, so leveling
// can remove it. Heading is the course (no sideslip).
//
// A value type with a fixed ring of marks: nothing allocates, a reset is `= {}`.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "insd/ins/alignment.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

class InMotionAlignment {
 public:
  // One IMU step before alignment: the specific force (FRD body) integrated over dt_s.
  void integrate(const Eigen::Vector3d& accel_m_s2, double dt_s) {
    f_integral_ += accel_m_s2 * dt_s;
    f_time_s_ += dt_s;
  }

  // A fix with a velocity, marked with the integral's value now; its antenna position (and its
  // own position variances, without a geoid term) ride along for the average.
  void mark(std::int64_t t_ns, const Eigen::Vector2d& v_ne_m_s,
            const navmath::wgs84::Geodetic& antenna, bool has_alt, double var_h_m2,
            double var_v_m2);

  struct Solution {
    RollPitch level{};
    double yaw_rad = 0.0;
    Eigen::Vector3d accel_ned_m_s2 = Eigen::Vector3d::Zero();  // mean acceleration over ground
  };
  // The attitude at a fix of epoch t_ns with velocity v_ne_m_s, when the speed reaches
  // min_speed_m_s and a marked fix 0.3 to 1.05 s older gives the baseline; false otherwise.
  // The accelerometer bias (FRD body) is removed from the specific force first.
  bool solve(std::int64_t t_ns, const Eigen::Vector2d& v_ne_m_s, double min_speed_m_s,
             const Eigen::Vector3d& accel_bias_m_s2, Solution& out) const;

  // The antenna position of a fix averaged with the marked fixes of the last second, each moved
  // forward by the GNSS velocity (trapezoid: exact under constant acceleration); the variances
  // are those of the average. The geoid term is common to every fix averaged: it is added whole.
  struct AveragedFix {
    navmath::wgs84::Geodetic antenna{};
    double var_h_m2 = 0.0, var_v_m2 = 0.0;
  };
  struct Fix {
    std::int64_t t_ns = 0;
    navmath::wgs84::Geodetic antenna{};
    bool has_alt = false;
    double var_h_m2 = 0.0, var_v_m2 = 0.0;  // the fix's own noise
    double geoid_var_m2 = 0.0;
  };
  AveragedFix average_recent(const Fix& fix, const Eigen::Vector2d& v_ne_m_s,
                             double vel_noise_m_s) const;

 private:
  struct VelocityMark {
    std::int64_t t_ns = 0;
    Eigen::Vector2d v_ne = Eigen::Vector2d::Zero();
    Eigen::Vector3d f_integral = Eigen::Vector3d::Zero();
    double f_time_s = 0.0;
    navmath::wgs84::Geodetic antenna{};
    bool has_alt = false;
    double var_h_m2 = 0.0, var_v_m2 = 0.0;
  };
  static constexpr int kMarks = 32;
  std::array<VelocityMark, kMarks> marks_{};
  int n_marks_ = 0;
  int next_mark_ = 0;
  Eigen::Vector3d f_integral_ = Eigen::Vector3d::Zero();
  double f_time_s_ = 0.0;
};

}  // namespace insd::ins
