// The seed's Euler model: every Jacobian against a central finite difference of its function.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/attitude/euler_model.hpp"
#include "insd/navmath/rotation.hpp"

namespace {

namespace em = insd::attitude::euler_model;

template <class Fn>
Eigen::Matrix3d numeric_jacobian(Fn fn, const Eigen::Vector3d& x) {
  Eigen::Matrix3d J;
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d dx = Eigen::Vector3d::Zero();
    dx(i) = h;
    J.col(i) = (fn(x + dx) - fn(x - dx)) / (2.0 * h);
  }
  return J;
}

const Eigen::Vector3d kAttitudes[] = {{0.0, 0.0, 0.0},   {0.4, -0.7, 2.0}, {-2.5, 1.2, -1.0},
                                      {3.0, 0.3, 0.5},   {1.0, -1.4, 3.0}};
const Eigen::Vector3d kRates{0.3, -0.8, 1.1};

TEST(EulerModel, StateJacobianMatchesFiniteDifference) {
  for (const auto& e : kAttitudes) {
    const Eigen::Matrix3d num =
        numeric_jacobian([](const Eigen::Vector3d& x) { return em::euler_rates(x, kRates); }, e);
    EXPECT_LT((em::euler_rates_jacobian_state(e, kRates) - num).norm(), 1e-6) << e.transpose();
  }
}

TEST(EulerModel, RateJacobianMatchesFiniteDifference) {
  for (const auto& e : kAttitudes) {
    const Eigen::Matrix3d num =
        numeric_jacobian([&](const Eigen::Vector3d& w) { return em::euler_rates(e, w); }, kRates);
    EXPECT_LT((em::euler_rates_jacobian_rate(e) - num).norm(), 1e-6) << e.transpose();
  }
}

TEST(EulerModel, ObservationJacobianMatchesFiniteDifference) {
  for (const auto& e : kAttitudes) {
    const Eigen::Matrix3d num = numeric_jacobian(
        [](const Eigen::Vector3d& x) { return em::specific_force_at_rest(x, 9.81); }, e);
    EXPECT_LT((em::specific_force_jacobian(e, 9.81) - num).norm(), 1e-6) << e.transpose();
  }
}

TEST(EulerModel, SpecificForceIsGravityRotatedIntoBody) {
  for (const auto& e : kAttitudes) {
    const Eigen::Vector3d expected =
        insd::navmath::quat_from_euler(e).conjugate() * Eigen::Vector3d(0.0, 0.0, -9.81);
    EXPECT_LT((em::specific_force_at_rest(e, 9.81) - expected).norm(), 1e-12);
  }
}

TEST(EulerModel, Rk4FollowsTheQuaternionIntegralOfAConstantRate) {
  Eigen::Vector3d e(0.2, 0.3, -0.4);
  Eigen::Quaterniond q = insd::navmath::quat_from_euler(e);
  const double h = 0.01;
  for (int k = 0; k < 100; ++k) {
    e = em::rk4_step(e, kRates, h);
    q = q * insd::navmath::quat_exp(kRates * h);
  }
  EXPECT_LT(insd::navmath::angle_between(insd::navmath::quat_from_euler(e), q), 1e-6);
}

TEST(EulerModel, TiltCompensatedHeadingRecoversYawAtAnyTilt) {
  const Eigen::Vector3d field_ned(20.0, 0.0, 45.0);  // magnetic north, dip 66 deg
  for (const auto& e : kAttitudes) {
    const Eigen::Vector3d m_b = insd::navmath::quat_from_euler(e).conjugate() * field_ned;
    const double psi = em::tilt_compensated_heading(e.x(), e.y(), m_b);
    EXPECT_NEAR(std::remainder(psi - e.z(), 2.0 * M_PI), 0.0, 1e-9) << e.transpose();
  }
}

}  // namespace
