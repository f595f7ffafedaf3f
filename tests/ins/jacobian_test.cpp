// The filter's linearisation against finite differences of the models it linearises: F against
// the nominal mechanisation, each H against its measurement function.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "insd/ins/error_state.hpp"
#include "insd/ins/error_state_filter.hpp"
#include "insd/ins/observations.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::ins {
namespace {

using Eigen::Vector3d;

// A moving, tilted state with biases: every block of F and H is non-zero here.
FullState sample_state() {
  FullState x;
  x.nav.q_nb = navmath::quat_from_euler(0.1, -0.2, 2.3);
  x.nav.v_ned_m_s = {12.0, -7.0, 0.8};
  x.nav.lat_rad = 0.8;
  x.nav.lon_rad = -1.3;
  x.nav.alt_m = 420.0;
  x.gyro_bias_rad_s = {0.01, -0.02, 0.005};
  x.accel_bias_m_s2 = {0.1, -0.05, 0.2};
  x.accel_scale = {0.01, -0.005, 0.008};
  return x;
}

const Vector3d kGyro(0.3, -0.2, 0.5);
const Vector3d kAccel(1.5, -2.0, -9.5);

FullState perturbed(const FullState& x, int j, double eps) {
  FullState y = x;
  StateVec dx = StateVec::Zero();
  dx(j) = eps;
  inject(y, dx);
  return y;
}

TEST(ErrorModel, TransitionMatchesFiniteDifferenceOfMechanisation) {
  const FullState x = sample_state();
  const double dt = 2e-4;
  const StateMat f = error_dynamics(x, kGyro, kAccel);
  const StateMat phi_model = StateMat::Identity() + f * dt + 0.5 * f * f * dt * dt;
  FullState x_prop = x;
  propagate_nominal(x_prop, kGyro, kAccel, dt);
  for (int j = 0; j < kStates; ++j) {
    // Central differences cancel the second-order terms, so the steps can be large enough for
    // the rounding of latitude in radians (~1e-9 m) to stay far below the effects measured.
    const double eps = (j >= kPos && j < kPos + 3) ? 1e-1 : 1e-3;
    FullState xp = perturbed(x, j, eps), xm = perturbed(x, j, -eps);
    propagate_nominal(xp, kGyro, kAccel, dt);
    propagate_nominal(xm, kGyro, kAccel, dt);
    const StateVec col = (error_between(x_prop, xp) - error_between(x_prop, xm)) / (2.0 * eps);
    for (int i = 0; i < kStates; ++i) {
      // Compare d(dx)/dt. Not in the model: the transport rate's and gravity's dependence on the
      // horizontal position (~1e-7 per unit error) and the body's rotation within the step
      // (dt |w| |f| ~ 1e-3).
      const double num = (col(i) - (i == j ? 1.0 : 0.0)) / dt;
      const double mod = (phi_model(i, j) - (i == j ? 1.0 : 0.0)) / dt;
      EXPECT_NEAR(num, mod, 1e-3 + 2e-3 * std::abs(mod)) << "F(" << i << ", " << j << ")";
    }
  }
}

// propagate_covariance multiplies by blocks on the promise that only the navigation rows of F are
// dense: a state given dynamics of its own (beyond a diagonal decay) must fail here, not silently.
TEST(ErrorModel, OnlyTheNavigationRowsOfTheTransitionAreDense) {
  FullState x = sample_state();
  x.gnss_error_ned_m = {1.0, -0.5, 2.0};
  const StateMat f = error_dynamics(x, kGyro, kAccel);
  for (int i = kNavStates; i < kStates; ++i) {
    for (int j = 0; j < kStates; ++j) {
      if (i != j) {
        EXPECT_EQ(f(i, j), 0.0) << "F(" << i << ", " << j << ")";
      }
    }
  }
  EXPECT_GT(f.topRows<kNavStates>().cwiseAbs().sum(), 1.0);
}

TEST(ErrorModel, BlockCovariancePropagationEqualsTheDenseProduct) {
  const FullState x = sample_state();
  StateMat f = error_dynamics(x, kGyro, kAccel) * 0.005;
  for (int i = 0; i < 3; ++i) f(kGnssError + i, kGnssError + i) = -0.005 / 60.0;  // the receiver's decay
  const StateMat a = StateMat::Random();
  const StateMat p = a * a.transpose() + StateMat::Identity();  // any covariance
  const StateMat phi = StateMat::Identity() + f + 0.5 * f * f;
  const StateMat dense = phi * p * phi.transpose();
  EXPECT_LT((propagate_covariance(p, f) - dense).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff());
}

// A prediction given a linearisation force (a multirotor's low-passed specific force,
// InsFilter::on_imu) moves the covariance as a prediction from that force would, and the nominal
// state with the reading: the vibration in the reading reaches the velocity, not the covariance's
// coupling of attitude and velocity.
TEST(ErrorModel, ThePredictionsCovarianceFollowsTheLinearisationForce) {
  ErrorStateFilter shaken, clean, raw;
  shaken.x = clean.x = raw.x = sample_state();
  const StateMat a = StateMat::Random();
  shaken.p = clean.p = raw.p = a * a.transpose() + StateMat::Identity();
  const Vector3d vibration(1.2, -0.9, 1.6);
  const Vector3d reading = kAccel + vibration;
  ProcessNoise q;
  q.accel_m_s2_sqrt_hz = 0.05;
  shaken.predict(kGyro, reading, 0.005, q, &kAccel);
  clean.predict(kGyro, kAccel, 0.005, q);
  raw.predict(kGyro, reading, 0.005, q);
  EXPECT_LT((shaken.p - clean.p).cwiseAbs().maxCoeff(), 1e-12 * clean.p.cwiseAbs().maxCoeff());
  EXPECT_GT((raw.p - clean.p).cwiseAbs().maxCoeff(), 1e-6 * clean.p.cwiseAbs().maxCoeff());
  EXPECT_EQ(shaken.x.nav.v_ned_m_s, raw.x.nav.v_ned_m_s);
  EXPECT_NE(shaken.x.nav.v_ned_m_s, clean.x.nav.v_ned_m_s);
}

// A heading error times a tilt error moves the velocity by a term the linear model drops: for
// errors drawn from a covariance, the velocity error the nominal mechanisation makes over a
// second, less what the transition matrix predicts from each draw, has the variance of
// g dpsi dtheta_N / 2 (east alike), and add_heading_tilt_noise with tau = T / 2 (white noise of
// that density over T) adds the same. The draws correlate the north tilt with the heading, so
// the product's 2 s_ab^2 counts too. A coefficient of g instead of g / 2 (the first-order model's
// force swapped for the truth's) would add four times the variance, and fail here.
TEST(ErrorModel, AHeadingErrorTimesATiltErrorMovesTheVelocityAsTheAddedNoiseSays) {
  FullState est;
  est.nav.q_nb = navmath::quat_from_euler(0.0, 0.0, 0.7);
  est.nav.v_ned_m_s = Vector3d::Zero();
  est.nav.lat_rad = 0.7;
  est.nav.alt_m = 100.0;
  const double dt = 0.01, t_s = 1.0;
  const int steps = static_cast<int>(t_s / dt + 0.5);
  const Vector3d gyro = Vector3d::Zero();
  // A hover: the reading is what holds the estimate still (normal gravity up, in body FRD).
  FullState probe = est;
  propagate_nominal(probe, gyro, Vector3d(0.0, 0.0, -9.8), 1.0);
  const Vector3d accel(0.0, 0.0, -9.8 + probe.nav.v_ned_m_s.z());
  const double s_n = navmath::deg_to_rad(2.0), s_e = navmath::deg_to_rad(1.5), s_psi = navmath::deg_to_rad(17.0), rho = 0.5;
  Eigen::Matrix3d p_att;
  p_att << s_n * s_n, 0.0, rho * s_n * s_psi, 0.0, s_e * s_e, 0.0, rho * s_n * s_psi, 0.0, s_psi * s_psi;
  const Eigen::Matrix3d chol = p_att.llt().matrixL();
  // The transition over T, and each draw's nominal run beside the estimate's.
  StateMat phi = StateMat::Identity();
  FullState e = est;
  std::vector<FullState> truths;
  std::mt19937 rng(11);
  std::normal_distribution<double> unit(0.0, 1.0);
  constexpr int kDraws = 4000;
  std::vector<Vector3d> dtheta(kDraws);
  for (int k = 0; k < kDraws; ++k) {
    dtheta[k] = chol * Vector3d(unit(rng), unit(rng), unit(rng));
    FullState t = est;
    t.nav.q_nb = navmath::quat_exp(dtheta[k]) * est.nav.q_nb;
    truths.push_back(t);
  }
  for (int i = 0; i < steps; ++i) {
    phi = (StateMat::Identity() + error_dynamics(e, gyro, accel) * dt) * phi;
    propagate_nominal(e, gyro, accel, dt);
    for (FullState& t : truths) propagate_nominal(t, gyro, accel, dt);
  }
  Eigen::Vector2d sum_sq = Eigen::Vector2d::Zero();
  for (int k = 0; k < kDraws; ++k) {
    StateVec dx0 = StateVec::Zero();
    dx0.segment<3>(kAtt) = dtheta[k];
    const Eigen::Vector2d linear = (phi * dx0).segment<2>(kVel);
    const Eigen::Vector2d moved = (truths[k].nav.v_ned_m_s - e.nav.v_ned_m_s).head<2>();
    sum_sq += (moved - linear).cwiseAbs2();
  }
  const Eigen::Vector2d dropped_var = sum_sq / kDraws;
  StateMat p = StateMat::Zero();
  p.block<3, 3>(kAtt, kAtt) = p_att;
  add_heading_tilt_noise(p, 0.5 * t_s, t_s);
  std::printf("velocity variance the linear model drops over %.0f s: N %.3g E %.3g (m/s)^2; added N %.3g E %.3g\n",
              t_s, dropped_var.x(), dropped_var.y(), p(kVel, kVel), p(kVel + 1, kVel + 1));
  // Sampling: 2.2 % of a variance at 4000 draws; the third-order term ~ s_psi^2 / 3 = 3 %.
  EXPECT_NEAR(p(kVel, kVel) / dropped_var.x(), 1.0, 0.12);
  EXPECT_NEAR(p(kVel + 1, kVel + 1) / dropped_var.y(), 1.0, 0.12);
  // The north share is 1.5 times its uncorrelated value, the east's is not.
  EXPECT_GT(p(kVel, kVel) / (s_n * s_n), 1.3 * p(kVel + 1, kVel + 1) / (s_e * s_e));
  // With the heading known, the term is nothing.
  StateMat known = StateMat::Zero();
  known.block<2, 2>(kAtt, kAtt) = p_att.topLeftCorner<2, 2>();
  add_heading_tilt_noise(known, 1.0, 1.0);
  EXPECT_EQ(known(kVel, kVel), 0.0);
  EXPECT_EQ(known(kVel + 1, kVel + 1), 0.0);
}

// The update's expanded Joseph form against the textbook one, with a held state (its gain row
// zeroed: not the optimal gain, where the short forms would be wrong and Joseph's is not).
TEST(ErrorModel, UpdateCovarianceIsTheJosephForm) {
  ErrorStateFilter kf;
  kf.x = sample_state();
  const StateMat a = StateMat::Random();
  kf.p = a * a.transpose() * 0.01 + StateMat::Identity() * 1e-3;
  Eigen::Matrix<double, 2, kStates> h = Eigen::Matrix<double, 2, kStates>::Random();
  const Eigen::Matrix2d r = Eigen::Vector2d(0.3, 0.5).asDiagonal();
  const int held = kAccelBias + 1;
  const StateMat p0 = kf.p;
  Eigen::Matrix<double, kStates, 2> k = p0 * h.transpose() * (h * p0 * h.transpose() + r).inverse();
  k.row(held).setZero();
  const StateMat ikh = StateMat::Identity() - k * h;
  const StateMat joseph = ikh * p0 * ikh.transpose() + k * r * k.transpose();
  ASSERT_TRUE(kf.update<2>(Eigen::Vector2d(0.01, -0.02), h, r, 1e6, held).accepted);
  EXPECT_LT((kf.p - joseph).cwiseAbs().maxCoeff(), 1e-12 * joseph.cwiseAbs().maxCoeff());
  EXPECT_DOUBLE_EQ(kf.p(held, held), p0(held, held));  // a held state's variance unchanged
}

template <int M, typename Fn>
void expect_jacobian_matches(const FullState& x, const Observation<M>& o, Fn observe,
                             bool wrap_angles = false) {
  for (int j = 0; j < kStates; ++j) {
    const double eps = (j >= kPos && j < kPos + 3) ? 1e-3 : 1e-6;
    const Eigen::Matrix<double, M, 1> hp = observe(perturbed(x, j, eps)).predicted;
    const Eigen::Matrix<double, M, 1> hm = observe(perturbed(x, j, -eps)).predicted;
    for (int i = 0; i < M; ++i) {
      double diff = hp(i) - hm(i);
      if (wrap_angles) diff = navmath::wrap_pi(diff);
      const double num = diff / (2.0 * eps);
      EXPECT_NEAR(num, o.h(i, j), 1e-5 + 1e-4 * std::abs(o.h(i, j))) << "H(" << i << ", " << j << ")";
    }
  }
}

TEST(Observations, AntennaPositionJacobianMatchesFiniteDifference) {
  const FullState x = sample_state();
  const Vector3d lever(0.8, -0.3, -1.2);
  auto fn = [&](const FullState& y) { return observe_antenna_position(y, x.nav, lever); };
  expect_jacobian_matches<3>(x, fn(x), fn);
}

TEST(Observations, AntennaVelocityJacobianMatchesFiniteDifference) {
  const FullState x = sample_state();
  const Vector3d lever(0.8, -0.3, -1.2);
  auto fn = [&](const FullState& y) { return observe_antenna_velocity_ne(y, kGyro, lever); };
  expect_jacobian_matches<2>(x, fn(x), fn);
}

TEST(Observations, ZeroVelocityJacobianMatchesFiniteDifference) {
  const FullState x = sample_state();
  auto fn = [](const FullState& y) { return observe_velocity_ned(y); };
  expect_jacobian_matches<3>(x, fn(x), fn);
}

TEST(Observations, NonHolonomicJacobianMatchesFiniteDifference) {
  const FullState x = sample_state();
  auto fn = [](const FullState& y) { return observe_body_lateral_vertical_velocity(y); };
  expect_jacobian_matches<2>(x, fn(x), fn);
}

TEST(Observations, YawJacobianMatchesFiniteDifference) {
  const FullState x = sample_state();
  auto fn = [](const FullState& y) { return observe_yaw(y); };
  expect_jacobian_matches<1>(x, fn(x), fn, true);
}

TEST(Observations, MagHeadingJacobianIncludesTheLevellingOfTheField) {
  const FullState x = sample_state();
  const Vector3d mag_b(18.0, -9.0, 41.0);  // a dipping field seen by the tilted body
  auto fn = [&](const FullState& y) { return observe_yaw_minus_mag_heading(y, mag_b, 0.1); };
  const Observation<1> o = fn(x);
  expect_jacobian_matches<1>(x, o, fn, true);
  // The levelling term is real: the plain yaw observation's tilt columns differ from it.
  const Observation<1> yaw_only = observe_yaw(x);
  EXPECT_GT(std::abs(o.h(0, kAtt + 0) - yaw_only.h(0, kAtt + 0)), 0.1);
}

// The seed's pitch holds rest nose-up at 90 deg, where ZYX yaw and roll are one axis: the heading
// update's H must stay the field's geometry there (tilt columns within tan(dip) of the levelled
// field), not a near-cancelling pair of tan(pitch) terms, and still match the measurement.
TEST(Observations, MagHeadingJacobianHoldsAtNinetyDegreesOfPitch) {
  const Vector3d field_ned(27.5, -1.0, 10.6);  // Quito, the seed's site: dip ~21 deg
  const double tan_dip = field_ned.z() / field_ned.head<2>().norm();
  for (const double pitch : {std::numbers::pi / 2.0 - 1e-7, std::numbers::pi / 2.0, std::numbers::pi / 2.0 - 0.02}) {
    FullState x = sample_state();
    x.nav.q_nb = navmath::quat_from_euler(0.3, pitch, 1.2);
    // What the magnetometer reads in that attitude, with a 0.5 deg heading error in the state.
    const Vector3d mag_b = (Eigen::AngleAxisd(0.0087, Vector3d::UnitZ()) * x.nav.q_nb).conjugate() * field_ned;
    auto fn = [&](const FullState& y) { return observe_yaw_minus_mag_heading(y, mag_b, std::atan2(-1.0, 27.5)); };
    const Observation<1> o = fn(x);
    EXPECT_NEAR(std::abs(o.predicted(0)), 0.0087, 1e-6) << "pitch " << pitch;
    EXPECT_LE(std::hypot(o.h(0, kAtt + 0), o.h(0, kAtt + 1)), tan_dip + 1e-6) << "pitch " << pitch;
    expect_jacobian_matches<1>(x, o, fn, true);
  }
}

TEST(Observations, MagFieldWithMotorsJacobianMatchesFiniteDifference) {
  FullState x = sample_state();
  x.motor_field_uT = Vector3d(2.0, -1.0, 4.0);
  const Vector3d ref_ned(21.4, 1.2, 43.3);
  auto fn = [&](const FullState& y) { return observe_mag_field_with_motors(y, ref_ned, 0.95); };
  const Observation<3> o = fn(x);
  expect_jacobian_matches<3>(x, o, fn);
  // The motors' columns are the thrust ratio; on the ground (r = 0) the reading knows nothing of c.
  EXPECT_NEAR(o.h(0, kMotorField), 0.95, 1e-12);
  const Observation<3> on_ground = observe_mag_field_with_motors(x, ref_ned, 0.0);
  EXPECT_TRUE((on_ground.h.block<3, 3>(0, kMotorField).isZero()));
}

TEST(Observations, GyroAtRestJacobianMatchesFiniteDifference) {
  const FullState x = sample_state();
  auto fn = [](const FullState& y) { return observe_gyro_at_rest(y); };
  expect_jacobian_matches<3>(x, fn(x), fn);
}

TEST(ErrorModel, InjectAndErrorBetweenAreInverse) {
  const FullState x = sample_state();
  StateVec dx;
  for (int i = 0; i < kStates; ++i) dx(i) = 1e-3 * (i + 1) * ((i % 2) ? -1.0 : 1.0);
  FullState y = x;
  inject(y, dx);
  EXPECT_LT((error_between(x, y) - dx).norm(), 1e-6);
}

}  // namespace
}  // namespace insd::ins
