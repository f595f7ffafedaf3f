// The seed paper's attitude model (section 2.1), with its Jacobians derived properly.
//
// State E = (roll phi, pitch theta, yaw psi), ZYX, body FRD (or any body: "roll" then simply
// absorbs a sensor frame whose z points up, e.g. phi ~ 180 deg for BROAD).
//
// Typos in the paper's eq. (5), found by deriving each Jacobian and checking it against finite
// differences (tests/attitude/euler_model_test.cpp):
//   F(0,1): "r cos(theta)/cos^2(theta)"   must be  r cos(phi)/cos^2(theta);
//   F(1,0): "-q + sin(phi) - r cos(phi)"  must be  -q sin(phi) - r cos(phi);
//   F(2,1): "r cos(phi) sin(phi)/cos^2"   must be  r cos(phi) sin(theta)/cos^2(theta);
//   G(0,*): "1 sin(phi)tan(theta), cos tan(theta)" is the row (1, sin(phi)tan(theta),
//           cos(phi)tan(theta)) of eq. (1) with a column lost and "phi" dropped;
//   G(2,1): "sin(phi) sin(theta)" must be sin(phi) sec(theta) (G is the matrix of eq. (1));
//   H: the printed 3x3 matrix is not the derivative of anything in the paper. Taking the
//      observation as the specific force of eq. (11) (f_b = -g_b, FRD), its Jacobian is
//      derived below; eq. (11) itself writes C_b^n (0, 0, b): it must be C_n^b (0, 0, g).
//   eq. (7)-(8): the LSM303 application note's tilt compensation, written for its own rotation
//      order (pitch applied before roll); with the ZYX angles of eq. (1) the compensated x
//      component also carries My sin(phi) sin(theta) and the y component is
//      My cos(phi) - Mz sin(phi); eq. (9) needs atan2 (not atan of a ratio, which loses the
//      quadrant) and, for FRD/NED, heading = atan2(-Myc, Mxc).
#pragma once

#include <Eigen/Core>

namespace insd::attitude::euler_model {

// eq. (1): Euler angle rates from the body rates omega = (p, q, r).
Eigen::Vector3d euler_rates(const Eigen::Vector3d& euler_rad, const Eigen::Vector3d& omega_rad_s);

// F = d(eq. 1)/dE, the corrected eq. (5) F.
Eigen::Matrix3d euler_rates_jacobian_state(const Eigen::Vector3d& euler_rad,
                                           const Eigen::Vector3d& omega_rad_s);

// G = d(eq. 1)/d(omega): the matrix of eq. (1) itself, the corrected eq. (5) G.
Eigen::Matrix3d euler_rates_jacobian_rate(const Eigen::Vector3d& euler_rad);

// eq. (2)-(4): one classical RK4 step of eq. (1) over h with the body rate held constant.
Eigen::Vector3d rk4_step(const Eigen::Vector3d& euler_rad, const Eigen::Vector3d& omega_rad_s,
                         double h_s);

// The specific force at rest, f_b = -g_b of eq. (11) = R_nb^T (0, 0, -g): the EKF's observation.
Eigen::Vector3d specific_force_at_rest(const Eigen::Vector3d& euler_rad, double g_m_s2);

// H = d(specific_force_at_rest)/dE (the corrected eq. (5) H, 3x3, last column zero).
Eigen::Matrix3d specific_force_jacobian(const Eigen::Vector3d& euler_rad, double g_m_s2);

// eq. (7)-(9) made consistent with ZYX/FRD: heading (rad, from magnetic north) of the body given
// roll and pitch and a body-frame field sample.
double tilt_compensated_heading(double roll_rad, double pitch_rad, const Eigen::Vector3d& mag_b);

}  // namespace insd::attitude::euler_model
