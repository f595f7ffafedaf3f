#include "insd/navmath/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "insd/navmath/angles.hpp"

using namespace insd::navmath;

TEST(Rotation, EulerRoundTripAwayFromThePole) {
  for (double roll : {-2.5, -0.3, 0.0, 1.1, 3.0})
    for (double pitch : {-1.4, -0.2, 0.0, 0.7, 1.5})
      for (double yaw : {-3.0, -1.0, 0.0, 2.0}) {
        const Eigen::Vector3d e = euler_from_quat(quat_from_euler(roll, pitch, yaw));
        EXPECT_NEAR(e.x(), roll, 1e-9);
        EXPECT_NEAR(e.y(), pitch, 1e-9);
        EXPECT_NEAR(e.z(), yaw, 1e-9);
      }
}

TEST(Rotation, PitchOfNinetyDegreesKeepsTheAttitude) {
  const Eigen::Quaterniond q = quat_from_euler(0.4, M_PI / 2.0, 1.0);
  const Eigen::Vector3d e = euler_from_quat(q);
  EXPECT_NEAR(e.y(), M_PI / 2.0, 1e-6);
  EXPECT_LT(angle_between(quat_from_euler(e), q), 1e-6);
}

TEST(Rotation, YawRotatesNorthTowardsEast) {
  // A body x axis yawed by +90 deg points east in NED.
  const Eigen::Vector3d v = quat_from_euler(0, 0, deg_to_rad(90)) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(v.y(), 1.0, 1e-12);
}

TEST(Rotation, ExpLogRoundTrip) {
  const Eigen::Vector3d r(0.3, -1.2, 0.5);
  EXPECT_LT((quat_log(quat_exp(r)) - r).norm(), 1e-12);
  EXPECT_LT((quat_log(quat_exp(Eigen::Vector3d(1e-12, 0, 0))) - Eigen::Vector3d(1e-12, 0, 0)).norm(), 1e-20);
}

TEST(Rotation, NedToEnuMapsNorthToY) {
  const Eigen::Vector3d north = enu_from_ned() * Eigen::Vector3d::UnitX();
  EXPECT_EQ(north, Eigen::Vector3d::UnitY());
  // An FRD body level and facing north in NED faces north (y) in ENU with z down->up flipped.
  const Eigen::Quaterniond q_eb = enu_attitude_from_ned(Eigen::Quaterniond::Identity());
  EXPECT_LT((q_eb * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT(angle_between(ned_attitude_from_enu(q_eb), Eigen::Quaterniond::Identity()), 1e-12);
}

TEST(Angles, WrapPiStaysInHalfOpenInterval) {
  EXPECT_NEAR(wrap_pi(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_pi(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_pi(0.5), 0.5, 1e-15);
}
