#include "insd/ins/error_state.hpp"

#include <cmath>

#include "insd/navmath/rotation.hpp"

namespace insd::ins {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using navmath::skew;

Vector3d corrected_specific_force(const FullState& x, const Vector3d& accel_meas_m_s2) {
  const Vector3d a = accel_meas_m_s2 - x.accel_bias_m_s2;
  return a - x.accel_scale.cwiseProduct(a);  // first order in s: (1 + s)^-1 ~ 1 - s
}

void propagate_nominal(FullState& x, const Vector3d& gyro_meas_rad_s,
                       const Vector3d& accel_meas_m_s2, double dt_s) {
  Vector3d w_b = gyro_meas_rad_s - x.gyro_bias_rad_s;
  w_b.z() -= x.gyro_scale_z * w_b.z();  // first order in s: (1 + s)^-1 ~ 1 - s
  mechanise(x.nav, w_b, corrected_specific_force(x, accel_meas_m_s2), dt_s);
}

StateMat error_dynamics(const FullState& x, const Vector3d& gyro_meas_rad_s,
                        const Vector3d& accel_meas_m_s2) {
  const NavSolution& s = x.nav;
  const EarthTerms e = earth_terms(s);
  const Matrix3d r_nb = s.q_nb.toRotationMatrix();
  const Vector3d f_b = corrected_specific_force(x, accel_meas_m_s2);
  const Vector3d f_n = r_nb * f_b;
  const Vector3d& v = s.v_ned_m_s;
  const double rm_h = e.rm_m + s.alt_m, rn_h = e.rn_m + s.alt_m;
  const double tan_lat = std::tan(s.lat_rad);

  // Transport rate's sensitivity to the velocity error (its position sensitivity is ~v/R^2:
  // negligible next to the sensors' noise).
  Matrix3d dwen_dv = Matrix3d::Zero();
  dwen_dv(0, 1) = 1.0 / rn_h;
  dwen_dv(1, 0) = -1.0 / rm_h;
  dwen_dv(2, 1) = -tan_lat / rn_h;

  StateMat f = StateMat::Zero();
  const Vector3d w_in = e.w_ie_n + e.w_en_n;
  // Attitude: the navigation frame's rotation, transport-rate error, gyro bias.
  f.block<3, 3>(kAtt, kAtt) = -skew(w_in);
  f.block<3, 3>(kAtt, kVel) = -dwen_dv;
  f.block<3, 3>(kAtt, kGyroBias) = -r_nb;
  // The z scale-factor error: the body-z rate it scales, about the body's z axis in NED.
  f.block<3, 1>(kAtt, kGyroScaleZ) = -r_nb.col(2) * (gyro_meas_rad_s.z() - x.gyro_bias_rad_s.z());
  // Velocity: tilt couples specific force in, Coriolis/transport, accelerometer bias, and the
  // vertical gravity gradient (dg/dh = -2g/R: the vertical channel's instability).
  f.block<3, 3>(kVel, kAtt) = -skew(f_n);
  f.block<3, 3>(kVel, kVel) = -skew(2.0 * e.w_ie_n + e.w_en_n) + skew(v) * dwen_dv;
  f(kVel + 2, kPos + 2) = -2.0 * e.g_n.z() / std::sqrt(rm_h * rn_h);
  // The scale errors: a bias error is read through (1 - s), a scale error ds as ds f per axis.
  f.block<3, 3>(kVel, kAccelBias) = -r_nb * (Vector3d::Ones() - x.accel_scale).asDiagonal();
  f.block<3, 3>(kVel, kAccelScale) = -r_nb * (accel_meas_m_s2 - x.accel_bias_m_s2).asDiagonal();
  // Position: the NED offset grows with the velocity error. The barometer's offset is a random
  // walk: no dynamics. The GNSS error's decay is the receiver's (ErrorStateFilter::predict).
  f.block<3, 3>(kPos, kVel) = Matrix3d::Identity();
  return f;
}

void inject(FullState& x, const StateVec& dx) {
  x.nav.q_nb = navmath::quat_exp(dx.segment<3>(kAtt)) * x.nav.q_nb;
  x.nav.q_nb.normalize();
  x.nav.v_ned_m_s += dx.segment<3>(kVel);
  displace(x.nav, dx.segment<3>(kPos));
  x.gyro_bias_rad_s += dx.segment<3>(kGyroBias);
  x.accel_bias_m_s2 += dx.segment<3>(kAccelBias);
  x.baro_offset_m += dx(kBaroOffset);
  x.wind_ne_m_s += dx.segment<2>(kWind);
  x.drag_coeff_1_s += dx(kDragCoeff);
  x.gnss_error_ned_m += dx.segment<3>(kGnssError);
  x.motor_field_uT += dx.segment<3>(kMotorField);
  x.accel_scale += dx.segment<3>(kAccelScale);
  x.baro_wash_coef += dx.segment<2>(kBaroWash);
  x.gyro_scale_z += dx(kGyroScaleZ);
}

StateVec error_between(const FullState& est, const FullState& truth) {
  StateVec dx;
  dx.segment<3>(kAtt) = navmath::quat_log(truth.nav.q_nb * est.nav.q_nb.conjugate());
  dx.segment<3>(kVel) = truth.nav.v_ned_m_s - est.nav.v_ned_m_s;
  dx.segment<3>(kPos) =
      local_offset_ned(est.nav, truth.nav.lat_rad, truth.nav.lon_rad, truth.nav.alt_m);
  dx.segment<3>(kGyroBias) = truth.gyro_bias_rad_s - est.gyro_bias_rad_s;
  dx.segment<3>(kAccelBias) = truth.accel_bias_m_s2 - est.accel_bias_m_s2;
  dx(kBaroOffset) = truth.baro_offset_m - est.baro_offset_m;
  dx.segment<2>(kWind) = truth.wind_ne_m_s - est.wind_ne_m_s;
  dx(kDragCoeff) = truth.drag_coeff_1_s - est.drag_coeff_1_s;
  dx.segment<3>(kGnssError) = truth.gnss_error_ned_m - est.gnss_error_ned_m;
  dx.segment<3>(kMotorField) = truth.motor_field_uT - est.motor_field_uT;
  dx.segment<3>(kAccelScale) = truth.accel_scale - est.accel_scale;
  dx.segment<2>(kBaroWash) = truth.baro_wash_coef - est.baro_wash_coef;
  dx(kGyroScaleZ) = truth.gyro_scale_z - est.gyro_scale_z;
  return dx;
}

}  // namespace insd::ins
