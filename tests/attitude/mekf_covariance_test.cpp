// The quaternion EKF's covariance arithmetic (block propagation, reduced gravity update, expanded
// Joseph form) against the textbook matrix forms it replaces: Phi P Phi^T + Q and
// (I - K H) P (I - K H)^T + K R K^T with the full H, from a full (correlated) covariance.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/attitude/mekf.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace {

using insd::attitude::Mekf;
using insd::attitude::MekfParams;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// A covariance with every cross term present (attitude-bias correlations as after motion).
Mat6 correlated_covariance() {
  Mat6 m;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) m(i, j) = std::sin(1.0 + 7.0 * i + 3.0 * j);
  Mat6 p = 1e-4 * (m * m.transpose()) + 1e-6 * Mat6::Identity();
  p.bottomRightCorner<3, 3>() *= 0.01;
  p.topRightCorner<3, 3>() *= 0.1;
  p.bottomLeftCorner<3, 3>() *= 0.1;
  return p;
}

// A running filter at q_nb with the covariance above (its learnt field is left to learn).
Mekf filter_at(const Eigen::Quaterniond& q_nb, const MekfParams& params = {}) {
  Mekf f(params);
  f.reset_to(q_nb, Eigen::Vector3d(0.001, -0.002, 0.0005));
  auto s = f.state();
  s.P = correlated_covariance();
  f.set_state(s);
  return f;
}

void expect_same_covariance(const Mat6& got, const Mat6& want) {
  EXPECT_LT((got - want).norm(), 1e-12 * want.norm()) << got << "\n\n" << want;
  EXPECT_TRUE(got == got.transpose()) << "not exactly symmetric";
}

Mat6 joseph(const Mat6& P, const Eigen::Matrix<double, 6, Eigen::Dynamic>& K,
            const Eigen::Matrix<double, Eigen::Dynamic, 6>& H, double r) {
  const Mat6 I_KH = Mat6::Identity() - K * H;
  return I_KH * P * I_KH.transpose() + r * K * K.transpose();
}

TEST(MekfCovariance, PropagationIsPhiPPhiTransposePlusQ) {
  const MekfParams p;
  const Eigen::Quaterniond q0 = insd::navmath::quat_from_euler(0.3, -0.2, 1.1);
  Mekf f = filter_at(q0, p);
  const Mat6 P0 = f.state().P;
  const double dt = 0.01;
  f.update_gyro(Eigen::Vector3d(0.4, -0.3, 0.9), dt);
  Mat6 phi = Mat6::Identity();
  phi.topRightCorner<3, 3>() = -f.q_nb().toRotationMatrix() * dt;
  Mat6 want = phi * P0 * phi.transpose();
  want.diagonal().head<3>().array() += p.gyro_noise_rad_s_rthz * p.gyro_noise_rad_s_rthz * dt;
  want.diagonal().tail<3>().array() += p.bias_walk_rad_s2_rthz * p.bias_walk_rad_s2_rthz * dt;
  expect_same_covariance(f.state().P, want);
}

TEST(MekfCovariance, GravityUpdateIsTheFullThreeRowJosephForm) {
  MekfParams p;
  p.accel_lpf_tau_s = 0.0;  // the update sees this sample itself
  const Eigen::Quaterniond q0 = insd::navmath::quat_from_euler(0.3, -0.2, 1.1);
  Mekf f = filter_at(q0, p);
  const Mat6 P0 = f.state().P;
  // The true attitude is tilted 0.02 rad from the estimate: a real innovation, inside the gate.
  const Eigen::Quaterniond q_true = insd::navmath::quat_exp(Eigen::Vector3d(0.02, -0.01, 0.0)) * q0;
  const Eigen::Vector3d a_ref(0.0, 0.0, -p.gravity_m_s2);
  const Eigen::Vector3d f_b = q_true.conjugate() * a_ref;
  f.update_accel(f_b, 0.01);
  ASSERT_FALSE(f.state().health.accel_rejected);

  const Eigen::Vector3d a_n = q0 * f_b;
  const double dyn = std::abs(a_n.norm() - p.gravity_m_s2);
  const double sigma = p.accel_noise_m_s2 + p.accel_dyn_gain * dyn;
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>() = insd::navmath::skew(a_ref);
  const Eigen::Matrix3d S = H * P0 * H.transpose() + sigma * sigma * Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 6, 3> K = P0 * H.transpose() * S.inverse();
  const Eigen::Vector3d nu = a_n * (p.gravity_m_s2 / a_n.norm()) - a_ref;
  expect_same_covariance(f.state().P, joseph(P0, K, H, sigma * sigma));
  EXPECT_NEAR(f.state().health.accel_test_ratio, nu.dot(S.inverse() * nu) / p.accel_gate_chi2, 1e-12);
  const Eigen::Vector3d dtheta = (K * nu).head<3>();
  EXPECT_LT(insd::navmath::angle_between(f.q_nb(), insd::navmath::quat_exp(dtheta) * q0), 1e-14);
}

TEST(MekfCovariance, HeadingUpdateIsTheJosephFormOfItsConstrainedGain) {
  const MekfParams p;
  const Eigen::Quaterniond q0 = insd::navmath::quat_from_euler(0.3, -0.2, 1.1);
  Mekf f = filter_at(q0, p);
  const Mat6 P0 = f.state().P;
  // The field as a body 0.05 rad further round sees it (magnetic north = true north here).
  const Eigen::Quaterniond q_true =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ())) * q0;
  const Eigen::Vector3d mag_b = q_true.conjugate() * Eigen::Vector3d(20.0, 0.0, 45.0);
  f.update_mag(mag_b, 0.01);
  ASSERT_FALSE(f.state().health.mag_rejected);

  const Eigen::Vector3d m_n = q0 * mag_b;
  const double nu = insd::navmath::wrap_pi(p.declination_rad - std::atan2(m_n.y(), m_n.x()));
  const double r = p.heading_noise_rad * p.heading_noise_rad;
  Eigen::Matrix<double, 6, 1> K = P0.col(2) / (P0(2, 2) + r);
  K.head<2>().setZero();
  const Eigen::Vector3d up_b = q0.conjugate() * Eigen::Vector3d::UnitZ();
  K.tail<3>() = up_b * up_b.dot(K.tail<3>());
  Eigen::Matrix<double, 1, 6> H = Eigen::Matrix<double, 1, 6>::Zero();
  H(2) = 1.0;
  expect_same_covariance(f.state().P, joseph(P0, K, H, r));
  const Eigen::Vector3d dtheta = (K * nu).head<3>();
  EXPECT_LT(insd::navmath::angle_between(f.q_nb(), insd::navmath::quat_exp(dtheta) * q0), 1e-14);
}

}  // namespace
