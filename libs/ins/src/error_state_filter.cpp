#include "insd/ins/error_state_filter.hpp"

#include "insd/navmath/atmosphere.hpp"

namespace insd::ins {

double chi2_gate(int dof) {
  switch (dof) {
    case 1: return 15.137;
    case 2: return 18.421;
    case 3: return 21.108;
    default: return 23.513;  // dof 4; insd never updates more than 3 rows at once
  }
}

StateMat propagate_covariance(const StateMat& p, const StateMat& f) {
  // phi = I + F + F^2 / 2. Only the navigation errors' rows of F are dense (error_state.cpp); the
  // others are zero but for the GNSS error's decay on its diagonal, and F's navigation rows do not
  // read the GNSS error, so phi is the identity but for its first kNavStates rows and a diagonal.
  const Eigen::Matrix<double, kNavStates, kStates> f_nav = f.topRows<kNavStates>();
  const Eigen::Matrix<double, kNavStates, kStates> phi_nav =
      StateMat::Identity().topRows<kNavStates>() + f_nav + 0.5 * f_nav.leftCols<kNavStates>() * f_nav;
  constexpr int kRest = kStates - kNavStates;
  const Eigen::Matrix<double, kRest, 1> d =
      (Eigen::Matrix<double, kRest, 1>::Ones() + f.diagonal().tail<kRest>() +
       0.5 * f.diagonal().tail<kRest>().cwiseAbs2());
  // phi P phi^T by blocks: 2 kNav N^2 instead of 2 N^3 (bench_ins).
  const Eigen::Matrix<double, kNavStates, kStates> m = phi_nav * p;
  StateMat out;
  out.topLeftCorner<kNavStates, kNavStates>() = m * phi_nav.transpose();
  out.topRightCorner<kNavStates, kRest>() = m.rightCols<kRest>() * d.asDiagonal();
  out.bottomLeftCorner<kRest, kNavStates>() = out.topRightCorner<kNavStates, kRest>().transpose();
  out.bottomRightCorner<kRest, kRest>() = d.asDiagonal() * p.bottomRightCorner<kRest, kRest>() * d.asDiagonal();
  return out;
}

void add_heading_tilt_noise(StateMat& p, double tau_s, double dt_s) {
  // The estimate's specific force in NED is f_hat = R_hat f_b, the truth's exp(dtheta) f_hat, so
  // the velocity error's rate is dtheta x f_hat + 1/2 dtheta x (dtheta x f_hat) + ...: the model
  // (error_dynamics) carries the first term, and the second, for f_hat about -g down, puts
  // -g dpsi dtheta_N / 2 into north velocity (east alike). A product of two errors: nothing with
  // the heading known, but a first heading of 30 deg sigma in a steady leg, where no acceleration
  // shows it, took GNSS velocity noise for heading through the tilt's coupling (60 deg off at
  // 3.5 sigma within 5 s, tests/ins/motor_field_test.cpp). The product of two zero-mean
  // Gaussians has variance s_a s_b + 2 s_ab^2; as white noise over its correlation time tau, its
  // density is twice that times tau. Left out: the accelerometer bias's error rotated by the
  // heading error (dpsi times R dba, of the same order), whose size in the tilt/bias pair a pad
  // cannot split is not the pair's sum; kHeadingTiltTau_s was chosen with it out.
  constexpr double kG_m_s2 = navmath::isa::kStandardGravity_m_s2;
  const double psi = p(kAtt + 2, kAtt + 2);
  for (int i = 0; i < 2; ++i) {
    const double cross = p(kAtt + i, kAtt + 2);
    const double var_m2_s4 = 0.25 * kG_m_s2 * kG_m_s2 * (p(kAtt + i, kAtt + i) * psi + 2.0 * cross * cross);
    p(kVel + i, kVel + i) += 2.0 * tau_s * var_m2_s4 * dt_s;
  }
}

void ErrorStateFilter::predict(const Eigen::Vector3d& gyro_meas_rad_s,
                               const Eigen::Vector3d& accel_meas_m_s2, double dt_s,
                               const ProcessNoise& q, const Eigen::Vector3d* accel_linearise_m_s2) {
  const Eigen::Vector3d& f_lin = accel_linearise_m_s2 != nullptr ? *accel_linearise_m_s2 : accel_meas_m_s2;
  StateMat f = error_dynamics(x, gyro_meas_rad_s, f_lin) * dt_s;
  propagate_nominal(x, gyro_meas_rad_s, accel_meas_m_s2, dt_s);
  const bool gnss_gm = q.gnss_error_tau_s > 0.0;
  if (gnss_gm) {
    // d(e)/dt = -e / tau + w: the error decays towards zero (nominal and error state alike).
    const double a = dt_s / q.gnss_error_tau_s;
    for (int i = 0; i < 3; ++i) f(kGnssError + i, kGnssError + i) = -a;
    x.gnss_error_ned_m *= 1.0 - a + 0.5 * a * a;  // the transition phi's own diagonal
  }
  p = propagate_covariance(p, f);
  if (gnss_gm) {
    // The driving noise that keeps the stationary 1-sigma: 2 sigma^2 / tau per second.
    const double k = 2.0 * dt_s / q.gnss_error_tau_s;
    const double sh = q.gnss_error_sigma_h_m, sv = q.gnss_error_sigma_v_m;
    p(kGnssError, kGnssError) += k * sh * sh;
    p(kGnssError + 1, kGnssError + 1) += k * sh * sh;
    p(kGnssError + 2, kGnssError + 2) += k * sv * sv;
  }
  // The noise densities are isotropic, so rotating them into NED changes nothing.
  const double qa = q.gyro_rad_s_sqrt_hz * q.gyro_rad_s_sqrt_hz * dt_s;
  const double qv = q.accel_m_s2_sqrt_hz * q.accel_m_s2_sqrt_hz * dt_s;
  const double qbg = q.gyro_bias_rad_s2_sqrt_hz * q.gyro_bias_rad_s2_sqrt_hz * dt_s;
  const double qba = q.accel_bias_m_s3_sqrt_hz * q.accel_bias_m_s3_sqrt_hz * dt_s;
  const double qw = q.wind_m_s2_sqrt_hz * q.wind_m_s2_sqrt_hz * dt_s;
  const double qk = q.drag_coeff_1_s2_sqrt_hz * q.drag_coeff_1_s2_sqrt_hz * dt_s;
  p(kWind, kWind) += qw;
  p(kWind + 1, kWind + 1) += qw;
  p(kDragCoeff, kDragCoeff) += qk;
  const double qm = q.motor_field_uT_sqrt_s * q.motor_field_uT_sqrt_s * dt_s;
  for (int i = 0; i < 3; ++i) {
    p(kAtt + i, kAtt + i) += qa;
    p(kVel + i, kVel + i) += qv;
    p(kGyroBias + i, kGyroBias + i) += qbg;
    p(kAccelBias + i, kAccelBias + i) += qba;
    p(kMotorField + i, kMotorField + i) += qm;
  }
  if (q.gyro_scale_sigma > 0.0) {
    // A scale-factor error s turns an angle theta into an error s theta: about each body axis,
    // s^2 per radian turned, rotated into NED (as the attitude EKF's, mekf.cpp).
    const Eigen::Matrix3d r_nb = x.nav.q_nb.toRotationMatrix();
    const Eigen::Vector3d turned_rad = (q.turn_rate_b_rad_s * dt_s).cwiseAbs();
    p.block<3, 3>(kAtt, kAtt) +=
        (q.gyro_scale_sigma * q.gyro_scale_sigma) * (r_nb * turned_rad.asDiagonal() * r_nb.transpose());
  }
  if (q.heading_tilt_tau_s > 0.0) add_heading_tilt_noise(p, q.heading_tilt_tau_s, dt_s);
  p(kBaroOffset, kBaroOffset) += q.baro_offset_m_sqrt_s * q.baro_offset_m_sqrt_s * dt_s;
  p = 0.5 * (p + p.transpose()).eval();
}

}  // namespace insd::ins
