#include "insd/ins/error_state.hpp"

#include <cmath>

#include "insd/navmath/rotation.hpp"

namespace insd::ins {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using navmath::skew;

void propagate_nominal(FullState& x, const Vector3d& gyro_meas_rad_s,
                       const Vector3d& accel_meas_m_s2, double dt_s) {
  mechanise(x.nav, gyro_meas_rad_s - x.gyro_bias_rad_s, accel_meas_m_s2 - x.accel_bias_m_s2,
            dt_s);
}

StateMat error_dynamics(const FullState& x, const Vector3d& gyro_meas_rad_s,
                        const Vector3d& accel_meas_m_s2) {
  (void)gyro_meas_rad_s;  // the body rate enters only through the nominal attitude
  const NavSolution& s = x.nav;
  const EarthTerms e = earth_terms(s);
  const Matrix3d r_nb = s.q_nb.toRotationMatrix();
  const Vector3d f_n = r_nb * (accel_meas_m_s2 - x.accel_bias_m_s2);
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
  // Velocity: tilt couples specific force in, Coriolis/transport, accelerometer bias, and the
  // vertical gravity gradient (dg/dh = -2g/R: the vertical channel's instability).
  f.block<3, 3>(kVel, kAtt) = -skew(f_n);
  f.block<3, 3>(kVel, kVel) = -skew(2.0 * e.w_ie_n + e.w_en_n) + skew(v) * dwen_dv;
  f(kVel + 2, kPos + 2) = -2.0 * e.g_n.z() / std::sqrt(rm_h * rn_h);
  f.block<3, 3>(kVel, kAccelBias) = -r_nb;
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
  return dx;
}

}  // namespace insd::ins
