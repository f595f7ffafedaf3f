// The NED/FRD -> ENU/FLU conversion with rotations whose answer is known by hand.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "insd/dds/ros_frames.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace {

using insd::dds::enu_flu_attitude;
using insd::navmath::deg_to_rad;
using insd::navmath::quat_from_euler;
using insd::navmath::to_array;

constexpr double kTol = 1e-12;

// ROS attitude as a rotation matrix: columns are the FLU body axes expressed in ENU.
Eigen::Matrix3d ros_matrix(double roll_deg, double pitch_deg, double yaw_deg) {
  return enu_flu_attitude(to_array(quat_from_euler(deg_to_rad(roll_deg), deg_to_rad(pitch_deg), deg_to_rad(yaw_deg))))
      .toRotationMatrix();
}

TEST(RosFrames, LevelFacingNorthIsYaw90AboutEnuUp) {
  const Eigen::Matrix3d r = ros_matrix(0, 0, 0);
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(0, 1, 0), kTol)) << r;   // forward -> north (ENU y)
  EXPECT_TRUE(r.col(1).isApprox(Eigen::Vector3d(-1, 0, 0), kTol)) << r;  // left -> west
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d(0, 0, 1), kTol)) << r;   // up -> up
  const Eigen::Quaterniond q = enu_flu_attitude({1, 0, 0, 0});
  EXPECT_NEAR(std::abs(q.w()), std::cos(std::numbers::pi / 4), kTol);
  EXPECT_NEAR(std::abs(q.z()), std::sin(std::numbers::pi / 4), kTol);
}

TEST(RosFrames, FacingEastIsRosIdentity) {
  EXPECT_TRUE(ros_matrix(0, 0, 90).isApprox(Eigen::Matrix3d::Identity(), kTol));
}

TEST(RosFrames, RightWingDownIsPositiveRosRoll) {
  // NED roll +30 deg facing east: the left wing rises, a positive rotation about FLU x.
  const Eigen::Matrix3d r = ros_matrix(30, 0, 90);
  const double c = std::cos(deg_to_rad(30)), s = std::sin(deg_to_rad(30));
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(1, 0, 0), kTol)) << r;
  EXPECT_TRUE(r.col(1).isApprox(Eigen::Vector3d(0, c, s), kTol)) << r;  // left wing up
}

TEST(RosFrames, NoseUpIsNegativeRosPitch) {
  // NED pitch +10 deg facing east: nose rises, FLU pitch (about y = left) is -10 deg.
  const Eigen::Matrix3d r = ros_matrix(0, 10, 90);
  EXPECT_NEAR(r.col(0).z(), std::sin(deg_to_rad(10)), kTol);
  const Eigen::Vector3d rpy = insd::navmath::euler_from_quat(Eigen::Quaterniond(r));
  EXPECT_NEAR(rpy.y(), -deg_to_rad(10), 1e-9);
}

TEST(RosFrames, BodyVectorsFlipYAndZ) {
  EXPECT_TRUE(insd::dds::flu_from_frd({0.1, 0.2, -9.81}).isApprox(Eigen::Vector3d(0.1, -0.2, 9.81), kTol));
}

TEST(RosFrames, WorldVectorsSwapNorthEastAndFlipDown) {
  EXPECT_TRUE(insd::dds::enu_from_ned({10, 20, -3}).isApprox(Eigen::Vector3d(20, 10, 3), kTol));
}

TEST(RosFrames, VarianceAboutNorthBecomesVarianceAboutEnuY) {
  const Eigen::Matrix3d c = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  const Eigen::Matrix3d e = insd::dds::enu_cov_from_ned(c);
  EXPECT_DOUBLE_EQ(e(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(e(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(e(2, 2), 3.0);
}

TEST(RosFrames, AttitudeRoundTripsThroughVectors) {
  // Consistency: rotating a body vector then converting equals converting then rotating.
  const insd::Quat q = to_array(quat_from_euler(0.3, -0.2, 1.1));
  const insd::Vec3 v_frd{0.5, -1.0, 2.0};
  const Eigen::Vector3d v_ned = insd::navmath::to_eigen(q) * insd::navmath::to_eigen(v_frd);
  const Eigen::Vector3d lhs = insd::dds::enu_from_ned(to_array(v_ned));
  const Eigen::Vector3d rhs = enu_flu_attitude(q) * insd::dds::flu_from_frd(v_frd);
  EXPECT_TRUE(lhs.isApprox(rhs, 1e-12));
}

}  // namespace
