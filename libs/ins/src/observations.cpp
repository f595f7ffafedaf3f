#include "insd/ins/observations.hpp"

#include <cmath>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using navmath::skew;

// With R_true = Exp(dtheta) R: d(R a) = dtheta x (R a) = -skew(R a) dtheta, and
// d(R^T b) = R^T skew(b) dtheta.

Observation<3> observe_antenna_position(const FullState& x, const NavSolution& ref,
                                        const Vector3d& lever_b_m) {
  Observation<3> o;
  const Vector3d lever_n = x.nav.q_nb * lever_b_m;
  o.predicted = local_offset_ned(ref, x.nav.lat_rad, x.nav.lon_rad, x.nav.alt_m) + lever_n;
  o.h.block<3, 3>(0, kAtt) = -skew(lever_n);
  o.h.block<3, 3>(0, kPos) = Matrix3d::Identity();
  return o;
}

Observation<3> observe_antenna_velocity_ned(const FullState& x, const Vector3d& gyro_meas_rad_s,
                                            const Vector3d& lever_b_m) {
  Observation<3> o;
  const Matrix3d r_nb = x.nav.q_nb.toRotationMatrix();
  const Vector3d w_b = gyro_meas_rad_s - x.gyro_bias_rad_s;
  const Vector3d lever_vel_n = r_nb * w_b.cross(lever_b_m);
  o.predicted = x.nav.v_ned_m_s + lever_vel_n;
  o.h.block<3, 3>(0, kAtt) = -skew(lever_vel_n);
  o.h.block<3, 3>(0, kVel) = Matrix3d::Identity();
  o.h.block<3, 3>(0, kGyroBias) = r_nb * skew(lever_b_m);  // d(w x l) = -dbg x l = l x dbg
  return o;
}

Observation<2> observe_antenna_velocity_ne(const FullState& x, const Vector3d& gyro_meas_rad_s,
                                           const Vector3d& lever_b_m) {
  const Observation<3> ned = observe_antenna_velocity_ned(x, gyro_meas_rad_s, lever_b_m);
  Observation<2> o;
  o.predicted = ned.predicted.head<2>();
  o.h = ned.h.topRows<2>();
  return o;
}

Observation<3> observe_velocity_ned(const FullState& x) {
  Observation<3> o;
  o.predicted = x.nav.v_ned_m_s;
  o.h.block<3, 3>(0, kVel) = Matrix3d::Identity();
  return o;
}

Observation<2> observe_body_lateral_vertical_velocity(const FullState& x) {
  Observation<2> o;
  const Matrix3d r_bn = x.nav.q_nb.toRotationMatrix().transpose();
  const Vector3d v_b = r_bn * x.nav.v_ned_m_s;
  o.predicted = v_b.tail<2>();
  Eigen::Matrix<double, 3, kStates> h = Eigen::Matrix<double, 3, kStates>::Zero();
  h.block<3, 3>(0, kAtt) = r_bn * skew(x.nav.v_ned_m_s);
  h.block<3, 3>(0, kVel) = r_bn;
  o.h = h.bottomRows<2>();
  return o;
}

Observation<1> observe_yaw(const FullState& x) {
  Observation<1> o;
  const Vector3d rpy = navmath::euler_from_quat(x.nav.q_nb);
  const double pitch = rpy.y(), yaw = rpy.z();
  o.predicted(0) = yaw;
  // dyaw = dtheta_D + tan(pitch) (cos(yaw) dtheta_N + sin(yaw) dtheta_E)
  o.h(0, kAtt + 0) = std::tan(pitch) * std::cos(yaw);
  o.h(0, kAtt + 1) = std::tan(pitch) * std::sin(yaw);
  o.h(0, kAtt + 2) = 1.0;
  return o;
}

Observation<1> observe_yaw_minus_mag_heading(const FullState& x, const Vector3d& m,
                                             double declination_rad) {
  Observation<1> o;
  // The field levelled with the state's attitude: its horizontal direction is the state's yaw
  // minus the tilt-compensated heading of eq. (7)-(9) (R_nb = Rz(yaw) Ry(pitch) Rx(roll)), so it
  // is the same measurement, taken about the NED down axis instead of through the Euler angles,
  // whose chain (tan(pitch), 1/cos(pitch)) is singular at 90 deg of pitch: there a near-cancelling
  // pair of terms of ~100 carried heading innovations into the tilt and, through it, into the
  // accelerometer bias (a 30 mg walk in a 35 s nose-up rest).
  const Vector3d m_n = x.nav.q_nb * m;
  const double h2 = m_n.head<2>().squaredNorm();
  if (!(h2 > 1e-12)) return o;  // a vertical field has no heading: H = 0 moves nothing
  o.predicted(0) = navmath::wrap_pi(std::atan2(m_n.y(), m_n.x()) - declination_rad);
  // d(m_n) = dtheta x m_n; the heading of m_n moves by (m_N dm_E - m_E dm_N) / h^2, and a tilt
  // error moves it by up to tan(dip) per radian (the levelling's part of H).
  o.h(0, kAtt + 0) = -m_n.x() * m_n.z() / h2;
  o.h(0, kAtt + 1) = -m_n.y() * m_n.z() / h2;
  o.h(0, kAtt + 2) = 1.0;
  return o;
}

Observation<3> observe_mag_field_with_motors(const FullState& x, const Vector3d& ref_ned_uT,
                                             double thrust_ratio) {
  Observation<3> o;
  const Matrix3d r_bn = x.nav.q_nb.toRotationMatrix().transpose();
  o.predicted = r_bn * ref_ned_uT + x.motor_field_uT * thrust_ratio;
  o.h.block<3, 3>(0, kAtt) = r_bn * skew(ref_ned_uT);
  o.h.block<3, 3>(0, kMotorField) = Matrix3d::Identity() * thrust_ratio;
  return o;
}

Observation<3> observe_gyro_at_rest(const FullState& x) {
  Observation<3> o;
  const Matrix3d r_bn = x.nav.q_nb.toRotationMatrix().transpose();
  const Vector3d w_ie_n = navmath::wgs84::earth_rate_ned(x.nav.lat_rad);
  o.predicted = x.gyro_bias_rad_s + r_bn * w_ie_n;
  o.h.block<3, 3>(0, kAtt) = r_bn * skew(w_ie_n);
  o.h.block<3, 3>(0, kGyroBias) = Matrix3d::Identity();
  return o;
}

}  // namespace insd::ins
