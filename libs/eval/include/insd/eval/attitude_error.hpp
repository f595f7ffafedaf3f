// Attitude error measures, exactly as BROAD defines them (Laidig et al., Data 6(7), 2021):
//   q_err = q_est * inv(q_truth)   (the error rotation expressed in the world frame)
//   total       = 2 acos|w|
//   heading     = 2 atan(|z / w|)          (the part about the world's vertical axis)
//   inclination = 2 acos(sqrt(w^2 + z^2))  (the rest: the tilt of the vertical)
// The world's vertical is z in both ENU and NED, so the figures do not depend on which of the two
// both quaternions use, as long as it is the same one.
#pragma once

#include <Eigen/Geometry>

namespace insd::eval {

struct AttitudeError {
  double total_rad = 0.0;
  double heading_rad = 0.0;
  double inclination_rad = 0.0;
};

AttitudeError broad_attitude_error(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_truth);

// The world-frame error rotation vector log(q_est * inv(q_truth)) (for the attitude NEES, whose
// variances are about the world axes).
Eigen::Vector3d attitude_error_vector(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_truth);

}  // namespace insd::eval
