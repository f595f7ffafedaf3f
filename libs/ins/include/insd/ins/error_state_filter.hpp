// The error-state Kalman filter core: nominal state + error covariance, prediction at the IMU
// rate, and a gated measurement update of any small dimension.
//
// Fixed-size Eigen only: nothing here allocates, so it runs on the real-time thread. The update
// computes the normalised innovation squared (NIS) and its test ratio against the chi-square
// gate of its dimension (> 1: rejected, the state untouched), Joseph-form covariance update, then
// folds the estimated error into the nominal state.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include "insd/ins/error_state.hpp"

namespace insd::ins {

// White-noise densities driving the error model (continuous time).
struct ProcessNoise {
  double gyro_rad_s_sqrt_hz = 0.0;        // angle random walk
  double accel_m_s2_sqrt_hz = 0.0;        // velocity random walk
  double gyro_bias_rad_s2_sqrt_hz = 0.0;  // gyro bias random walk
  double accel_bias_m_s3_sqrt_hz = 0.0;   // accelerometer bias random walk
  double gyro_scale_sigma = 0.0;          // scale-factor error: variance per radian turned
  // The body's turn rate the scale-factor error acts on (FRD): the gyro less its bias, smoothed so
  // that vibration, which swings the body back and forth without turning it, is not counted.
  Eigen::Vector3d turn_rate_b_rad_s = Eigen::Vector3d::Zero();
  double baro_offset_m_sqrt_s = 0.0;      // barometer offset random walk (0 until a barometer)
  double wind_m_s2_sqrt_hz = 0.0;         // wind random walk (0: the wind states stay put)
  double drag_coeff_1_s2_sqrt_hz = 0.0;   // drag coefficient random walk
  double motor_field_uT_sqrt_s = 0.0;     // motor-field coefficient random walk (0: inert)
  // The GNSS error's first-order Gauss-Markov process (error_state.hpp kGnssError): correlation
  // time and 1-sigma per axis (horizontal, vertical). tau 0: the states stay inert (white GNSS).
  double gnss_error_tau_s = 0.0;
  double gnss_error_sigma_h_m = 0.0;
  double gnss_error_sigma_v_m = 0.0;
  // The correlation time of the velocity error a heading error makes with a tilt error (s), which
  // the linear model cannot carry (add_heading_tilt_noise); 0 leaves that error out.
  double heading_tilt_tau_s = 0.0;
};

// phi P phi^T for phi = I + F + F^2 / 2 (the prediction's covariance step), by blocks: only the
// first kNavStates rows of F may be dense; every other row is zero but for its diagonal (a test
// holds error_dynamics to that, tests/ins/jacobian_test.cpp).
StateMat propagate_covariance(const StateMat& p, const StateMat& f);

// The horizontal velocity variance a heading error times a tilt error adds over dt_s, the
// second-order term of the velocity's error dynamics (ProcessNoise::heading_tilt_tau_s).
void add_heading_tilt_noise(StateMat& p, double tau_s, double dt_s);

struct UpdateResult {
  bool accepted = false;
  double test_ratio = 0.0;  // NIS / gate
};

// The 99.99 % chi-square quantile for 1..3 degrees of freedom: a rejection by chance once in
// ten thousand updates.
double chi2_gate(int dof);

class ErrorStateFilter {
 public:
  FullState x;
  StateMat p = StateMat::Identity();

  // The nominal state moves with the raw readings; the covariance with the error dynamics
  // linearised about accel_linearise_m_s2 (body FRD, a raw reading's scale), the reading itself
  // by default (InsFilter passes a multirotor's low-passed one: its rotors' vibration is noise on
  // the specific force, not a force the attitude's error turns).
  void predict(const Eigen::Vector3d& gyro_meas_rad_s, const Eigen::Vector3d& accel_meas_m_s2,
               double dt_s, const ProcessNoise& q, const Eigen::Vector3d* accel_linearise_m_s2 = nullptr);

  // measured - predicted = innovation; r = measurement noise covariance; gate_scale multiplies the
  // chi-square gate (a huge value disables gating). held: a state the update must not move (its
  // gain row zeroed; the Joseph form keeps the covariance right for any gain), -1 for none.
  template <int M>
  UpdateResult update(const Eigen::Matrix<double, M, 1>& innovation,
                      const Eigen::Matrix<double, M, kStates>& h,
                      const Eigen::Matrix<double, M, M>& r, double gate_scale, int held = -1) {
    const Eigen::Matrix<double, kStates, M> pht = p * h.transpose();
    const Eigen::Matrix<double, M, M> s = h * pht + r;
    const Eigen::Matrix<double, M, M> s_inv = s.inverse();
    const double nis = innovation.dot(s_inv * innovation);
    UpdateResult res;
    res.test_ratio = nis / (gate_scale * chi2_gate(M));
    if (!(res.test_ratio <= 1.0)) return res;  // also rejects NaN
    Eigen::Matrix<double, kStates, M> k = pht * s_inv;
    if (held >= 0) k.row(held).setZero();
    // The Joseph form (I - KH) P (I - KH)^T + K R K^T, expanded (exact for any K, the held row's
    // included): P - K HP - (K HP)^T + K S K^T, M N^2 instead of 2 N^3 (bench_ins).
    const StateMat khp = k * pht.transpose();
    p += k * s * k.transpose() - khp - khp.transpose();
    p = 0.5 * (p + p.transpose()).eval();
    inject(x, k * innovation);
    res.accepted = true;
    return res;
  }
};

}  // namespace insd::ins
