// Initial attitude from the sensors: leveling from the accelerometer (at rest, or with the
// vehicle's acceleration from GNSS removed), heading from a tilt-compensated magnetometer.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace insd::ins {

// What aligned an estimate (the records' AlignmentKind, in the filter's own terms; same order).
enum class AlignedBy : std::uint8_t {
  kNone = 0,
  kStaticRest,       // a clean rest: the rest detector's mean specific force
  kGravityAveraged,  // gravity averaged through vibration (gravity_averager.hpp)
  kGnssVelocity,     // in motion, fast enough: GNSS velocity and course (in_motion_alignment.hpp)
  kGnssCourse,       // a ground vehicle's GNSS course, at the speed's own sigma
  kHandover,         // another estimator's state
};

struct RollPitch {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

// Roll and pitch from a specific force that is gravity's reaction alone (FRD body: reads about
// (0, 0, -g) when level).
RollPitch level_from_specific_force(const Eigen::Vector3d& f_b_m_s2);

// Roll and pitch of a moving vehicle: f_b is the mean specific force over an interval in which
// the vehicle accelerated by a_n (NED, from two GNSS velocities), heading yaw. The vehicle's
// acceleration is removed in the body frame through the attitude being solved for, so a few
// fixed-point iterations converge (the coupling is weak: |a| << g).
RollPitch level_in_motion(const Eigen::Vector3d& f_b_m_s2, const Eigen::Vector3d& a_n_m_s2,
                          double yaw_rad);

// Magnetic heading (from magnetic north, clockwise) of a tilted body: the field is levelled
// with roll and pitch, then its horizontal direction read. This is the seed's eq. (7)-(9)
// written for an FRD body frame (the seed's LSM303 axes differ in sign).
double tilt_compensated_heading(const Eigen::Vector3d& mag_b, double roll_rad, double pitch_rad);

// Norm and dip (inclination below the horizontal, positive down) of a field given in NED.
struct FieldShape {
  double norm = 0.0;
  double dip_rad = 0.0;
};
FieldShape field_shape(const Eigen::Vector3d& mag_n);

}  // namespace insd::ins
