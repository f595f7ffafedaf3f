// The one place where insd's frames meet ROS's (REP-103).
//
// insd: world NED, body FRD, q_nb rotates body vectors into NED.
// ROS:  world ENU, body FLU, the orientation rotates body vectors into ENU.
// Both swaps are proper rotations (det +1) and their own inverses, taken from navmath:
//   C_enu_ned = [[0,1,0],[1,0,0],[0,0,-1]]    C_flu_frd = diag(1,-1,-1)
// so R_enu_flu = C_enu_ned * R_nb * C_frd_flu. Every ROS quantity the sink publishes goes through
// the functions below; nothing else in the sink permutes axes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/records.hpp"

namespace insd::dds {

// The attitude conversion: FLU body in the ENU world, from insd's FRD body in NED.
// Level and facing north (q_nb = identity) becomes a yaw of +90 deg about ENU up.
Eigen::Quaterniond enu_flu_attitude(const Quat& q_nb);

// A body-frame vector, FRD -> FLU.
Eigen::Vector3d flu_from_frd(const Vec3& v_frd);
// A world-frame vector, NED -> ENU.
Eigen::Vector3d enu_from_ned(const Vec3& v_ned);

// Covariances of vectors (or small error angles) about those same axes: C' = M C M^T.
Eigen::Matrix3d flu_cov_from_frd(const Eigen::Matrix3d& c_frd);
Eigen::Matrix3d enu_cov_from_ned(const Eigen::Matrix3d& c_ned);

}  // namespace insd::dds
