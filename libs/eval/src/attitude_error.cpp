#include "insd/eval/attitude_error.hpp"

#include <cmath>
#include <numbers>

#include "insd/navmath/rotation.hpp"

namespace insd::eval {

AttitudeError broad_attitude_error(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_truth) {
  const Eigen::Quaterniond e = (q_est.normalized() * q_truth.normalized().conjugate()).normalized();
  const double w = e.w(), x = e.x(), y = e.y(), z = e.z();
  // For a unit quaternion acos(c) = atan2(sqrt(1 - c^2), c): BROAD's acos forms written with
  // atan2, which are the same numbers without acos's loss of precision near zero error.
  AttitudeError out;
  out.total_rad = 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
  // atan(|z/w|) as atan2 so that w = 0 (a half turn about the vertical) gives pi.
  out.heading_rad = 2.0 * std::atan2(std::abs(z), std::abs(w));
  out.inclination_rad = 2.0 * std::atan2(std::sqrt(x * x + y * y), std::sqrt(w * w + z * z));
  return out;
}

Eigen::Vector3d attitude_error_vector(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_truth) {
  Eigen::Quaterniond e = (q_est.normalized() * q_truth.normalized().conjugate()).normalized();
  if (e.w() < 0.0) e.coeffs() = -e.coeffs();  // shortest rotation
  return navmath::quat_log(e);
}

}  // namespace insd::eval
