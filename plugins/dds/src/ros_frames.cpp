#include "insd/dds/ros_frames.hpp"

#include "insd/navmath/rotation.hpp"

namespace insd::dds {

Eigen::Quaterniond enu_flu_attitude(const Quat& q_nb) {
  // flu_from_frd() is its own inverse, so it also serves as C_frd_flu on the right.
  const Eigen::Matrix3d r_enu_flu =
      navmath::enu_from_ned() * navmath::to_eigen(q_nb).normalized().toRotationMatrix() *
      navmath::flu_from_frd();
  return Eigen::Quaterniond(r_enu_flu).normalized();
}

Eigen::Vector3d flu_from_frd(const Vec3& v_frd) { return navmath::flu_from_frd() * navmath::to_eigen(v_frd); }

Eigen::Vector3d enu_from_ned(const Vec3& v_ned) { return navmath::enu_from_ned() * navmath::to_eigen(v_ned); }

Eigen::Matrix3d flu_cov_from_frd(const Eigen::Matrix3d& c_frd) {
  const Eigen::Matrix3d m = navmath::flu_from_frd();
  return m * c_frd * m.transpose();
}

Eigen::Matrix3d enu_cov_from_ned(const Eigen::Matrix3d& c_ned) {
  const Eigen::Matrix3d m = navmath::enu_from_ned();
  return m * c_ned * m.transpose();
}

}  // namespace insd::dds
