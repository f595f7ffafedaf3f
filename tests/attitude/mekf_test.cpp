#include <cmath>

#include <gtest/gtest.h>

#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic_imu.hpp"

namespace {

using insd::attitude::Mekf;
using insd::attitude::MekfParams;
using insd::attitude::testing::SensorModel;
using insd::attitude::testing::run_core;
using insd::attitude::testing::SyntheticImu;
using insd::navmath::rad_to_deg;


double err_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return rad_to_deg(insd::navmath::angle_between(a, b));
}

// The gravity update's Jacobian: h(dtheta) = R(exp(dtheta) q)^T (0,0,-g) seen from NED is
// a_ref + [a_ref]x dtheta to first order, i.e. H = skew(a_ref) on the world-frame error.
TEST(Mekf, GravityJacobianMatchesFiniteDifference) {
  const Eigen::Quaterniond q = insd::navmath::quat_from_euler(0.5, -0.4, 1.2);
  const Eigen::Vector3d a_ref(0.0, 0.0, -9.81);
  const Eigen::Vector3d f_b = q.conjugate() * a_ref;  // what the true attitude q measures
  auto h = [&](const Eigen::Vector3d& dtheta) {
    // The estimate exp(-dtheta) q sees the measurement as exp(-dtheta) * (q f_b).
    const Eigen::Quaterniond q_est = insd::navmath::quat_exp(-dtheta) * q;
    return Eigen::Vector3d(q_est * f_b);
  };
  Eigen::Matrix3d num;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(i) = 1e-6;
    num.col(i) = (h(d) - h(-d)) / 2e-6;
  }
  EXPECT_LT((num - insd::navmath::skew(a_ref)).norm(), 1e-6);
}

TEST(Mekf, StaticAlignmentReportsItsUncertainty) {
  const Eigen::Quaterniond q_true = insd::navmath::quat_from_euler(0.1, 0.2, -2.0);
  SyntheticImu sim(SensorModel{}, q_true);
  Mekf f;
  run_core(f, sim, Eigen::Vector3d::Zero(), 0.02);
  EXPECT_LT(err_deg(f.q_nb(), q_true), 0.01);
  const auto& P = f.state().P;
  EXPECT_GT(P(0, 0), 0.0);
  EXPECT_GT(P(2, 2), P(0, 0));  // heading known less well than tilt
  EXPECT_TRUE(f.state().health.heading_initialised);
}

TEST(Mekf, TracksThroughNinetyDegreesPitch) {
  SensorModel m = insd::attitude::testing::seed_chips();
  SyntheticImu sim(m, Eigen::Quaterniond::Identity());
  Mekf f;
  run_core(f, sim, Eigen::Vector3d::Zero(), 5.0);
  run_core(f, sim, Eigen::Vector3d(0.0, M_PI / 6.0, 0.0), 3.0);  // pitch up to 90 deg
  run_core(f, sim, Eigen::Vector3d::Zero(), 30.0);
  EXPECT_NEAR(rad_to_deg(insd::navmath::euler_from_quat(sim.q_nb()).y()), 90.0, 0.1);
  EXPECT_LT(std::abs(rad_to_deg(insd::navmath::euler_from_quat(f.q_nb()).y()) - 90.0), 1.0);
  EXPECT_LT(err_deg(f.q_nb(), sim.q_nb()), 2.0);
  EXPECT_FALSE(f.state().health.numerical_fault);
}

TEST(Mekf, MagnetometerCannotTilt) {
  const Eigen::Quaterniond q_true = insd::navmath::quat_from_euler(0.3, -0.2, 1.0);
  SyntheticImu sim(SensorModel{}, q_true);
  MekfParams p;
  p.mag.norm_tol = 10.0;
  p.mag.dip_tol_rad = 10.0;
  p.mag_gate_chi2 = 1e12;
  Mekf f(p);
  run_core(f, sim, Eigen::Vector3d::Zero(), 2.0);
  const Eigen::Vector3d before = insd::navmath::euler_from_quat(f.q_nb());
  for (int k = 0; k < 300; ++k) f.update_mag(Eigen::Vector3d(-30.0, 25.0, 10.0), 0.01);
  const Eigen::Vector3d after = insd::navmath::euler_from_quat(f.q_nb());
  EXPECT_NEAR(after.x(), before.x(), 1e-9);
  EXPECT_NEAR(after.y(), before.y(), 1e-9);
  EXPECT_GT(std::abs(insd::navmath::wrap_pi(after.z() - before.z())), 0.1);
}

TEST(Mekf, RejectsDisturbedFieldAndFlagsIt) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  Mekf f;
  run_core(f, sim, Eigen::Vector3d::Zero(), 2.0);
  const double yaw0 = insd::navmath::euler_from_quat(f.q_nb()).z();
  for (int k = 0; k < 100; ++k) f.update_mag(Eigen::Vector3d(0.0, 60.0, 45.0), 0.01);
  EXPECT_TRUE(f.state().health.mag_disturbed);
  EXPECT_TRUE(f.state().health.mag_rejected);
  EXPECT_NEAR(insd::navmath::euler_from_quat(f.q_nb()).z(), yaw0, 1e-9);
}

TEST(Mekf, SiteFieldFixesTheReference) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  Mekf f;
  f.set_site_field(Eigen::Vector3d(20.0, 0.0, 45.0) * 1.3);  // the site says: 30 % stronger
  run_core(f, sim, Eigen::Vector3d::Zero(), 1.0);
  EXPECT_TRUE(f.state().health.mag_disturbed);
}

TEST(Mekf, SkipsAccelerometerFarFromGravity) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  Mekf f;
  run_core(f, sim, Eigen::Vector3d::Zero(), 5.0);
  // 3 s of 7 m/s^2 sideways: once the NED low-pass has seen it, | |f_lp| - g | > 2 m/s^2.
  // Believed, it would tilt the estimate by 35 deg.
  for (int k = 0; k < 300; ++k) {
    f.update_imu(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 7.0, -9.81), 0.01);
  }
  EXPECT_TRUE(f.state().health.accel_rejected);
  EXPECT_GT(f.state().health.accel_test_ratio, 1.0);
  EXPECT_LT(err_deg(f.q_nb(), Eigen::Quaterniond::Identity()), 5.0);
}

TEST(Mekf, LearnsGyroBiasAtRest) {
  SensorModel m;
  m.gyro_bias_rad_s = Eigen::Vector3d(0.01, -0.02, 0.015);
  m.gyro_noise_rad_s = 0.005;
  SyntheticImu sim(m, Eigen::Quaterniond::Identity());
  Mekf f;
  run_core(f, sim, Eigen::Vector3d::Zero(), 5.0);
  EXPECT_TRUE(f.state().health.at_rest);
  EXPECT_LT((f.state().gyro_bias_rad_s - m.gyro_bias_rad_s).norm(), 0.001);
  EXPECT_LT(f.state().P(5, 5), 1e-5);
}

TEST(Mekf, RecoversFromNonFiniteInputWithoutCorruption) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  Mekf f;
  run_core(f, sim, Eigen::Vector3d::Zero(), 1.0);
  const double nan = std::nan("");
  f.update_imu(Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, 0, -9.81), 0.01);
  f.update_mag(Eigen::Vector3d(0, nan, 0), 0.01);
  f.update_imu(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01);
  EXPECT_TRUE(f.q_nb().coeffs().allFinite());
  EXPECT_TRUE(f.state().P.allFinite());
  EXPECT_LT(err_deg(f.q_nb(), Eigen::Quaterniond::Identity()), 0.1);
}

TEST(EulerEkf, FlagsTheSingularityAtNinetyDegreesPitch) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  insd::attitude::EulerEkf f;
  run_core(f, sim, Eigen::Vector3d::Zero(), 2.0);
  run_core(f, sim, Eigen::Vector3d(0.0, M_PI / 6.0, 0.0), 3.0);
  EXPECT_TRUE(f.state().health.numerical_fault);
  EXPECT_TRUE(f.q_nb().coeffs().allFinite());
}

}  // namespace
