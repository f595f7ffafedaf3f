#include <gtest/gtest.h>

#include <cmath>

#include "insd/eval/attitude_error.hpp"
#include "insd/eval/estimate_track.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::eval {
namespace {

using navmath::deg_to_rad;
using navmath::rad_to_deg;

Eigen::Quaterniond some_attitude() { return navmath::quat_from_euler(0.3, -0.2, 1.1); }

TEST(BroadAttitudeError, RotationAboutTheVerticalIsPureHeading) {
  const Eigen::Quaterniond truth = some_attitude();
  // Error applied in the world frame: q_est = q_err * q_truth.
  const Eigen::Quaterniond est = Eigen::Quaterniond(Eigen::AngleAxisd(deg_to_rad(7.0), Eigen::Vector3d::UnitZ())) * truth;
  const AttitudeError e = broad_attitude_error(est, truth);
  EXPECT_NEAR(rad_to_deg(e.heading_rad), 7.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.total_rad), 7.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.inclination_rad), 0.0, 1e-6);
}

TEST(BroadAttitudeError, RotationAboutAHorizontalAxisIsPureInclination) {
  const Eigen::Quaterniond truth = some_attitude();
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 0.0).normalized();
  const Eigen::Quaterniond est = Eigen::Quaterniond(Eigen::AngleAxisd(deg_to_rad(4.0), axis)) * truth;
  const AttitudeError e = broad_attitude_error(est, truth);
  EXPECT_NEAR(rad_to_deg(e.inclination_rad), 4.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.total_rad), 4.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.heading_rad), 0.0, 1e-6);
}

TEST(BroadAttitudeError, MatchesBroadsAcosFormulasForAMixedError) {
  const Eigen::Quaterniond truth = some_attitude();
  const Eigen::Quaterniond err(Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  const AttitudeError e = broad_attitude_error(err * truth, truth);
  const double w = err.w(), z = err.z();
  EXPECT_NEAR(e.total_rad, 2.0 * std::acos(std::abs(w)), 1e-12);
  EXPECT_NEAR(e.heading_rad, 2.0 * std::atan(std::abs(z / w)), 1e-12);
  EXPECT_NEAR(e.inclination_rad, 2.0 * std::acos(std::sqrt(w * w + z * z)), 1e-12);
  EXPECT_GT(e.heading_rad, 0.1);
  EXPECT_GT(e.inclination_rad, 0.1);
}

TEST(BroadAttitudeError, SignOfTheQuaternionDoesNotMatter) {
  const Eigen::Quaterniond truth = some_attitude();
  Eigen::Quaterniond est = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())) * truth;
  est.coeffs() = -est.coeffs();
  EXPECT_NEAR(broad_attitude_error(est, truth).total_rad, 0.1, 1e-9);
  EXPECT_NEAR(broad_attitude_error(truth, truth).total_rad, 0.0, 1e-7);
}

TEST(BroadAttitudeError, ErrorVectorIsInTheWorldFrame) {
  const Eigen::Quaterniond truth = some_attitude();
  const Eigen::Quaterniond est = Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX())) * truth;
  const Eigen::Vector3d v = attitude_error_vector(est, truth);
  EXPECT_NEAR(v.x(), 0.02, 1e-12);
  EXPECT_NEAR(v.y(), 0.0, 1e-12);
  EXPECT_NEAR(v.z(), 0.0, 1e-12);
}

TEST(EstimateTrack, SlerpsQuaternionsAndInterpolatesVectorsLinearly) {
  EstimateSample a, b;
  a.t_ns = 0;
  b.t_ns = 100;
  a.q_nb = navmath::to_array(Eigen::Quaterniond::Identity());
  b.q_nb = navmath::to_array(Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ())));
  a.p_ned_m = {0.0, 0.0, 0.0};
  b.p_ned_m = {10.0, -4.0, 2.0};
  const EstimateTrack track({b, a});  // out of order on purpose
  const auto m = track.at(25);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(navmath::angle_between(navmath::to_eigen(m->q_nb), Eigen::Quaterniond::Identity()), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(m->p_ned_m[0], 2.5);
  EXPECT_DOUBLE_EQ(m->p_ned_m[1], -1.0);
  EXPECT_FALSE(track.at(-1).has_value());
  EXPECT_FALSE(track.at(101).has_value());
}

TEST(EstimateTrack, DoesNotBridgeGaps) {
  EstimateSample a, b;
  a.t_ns = 0;
  b.t_ns = 5'000'000'000;
  const EstimateTrack track({a, b}, 1'000'000'000);
  EXPECT_FALSE(track.at(2'000'000'000).has_value());
  EXPECT_TRUE(track.at(5'000'000'000).has_value());
}

}  // namespace
}  // namespace insd::eval
