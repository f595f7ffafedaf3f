#include "insd/ins/gnss_updates.hpp"

#include "insd/ins/observations.hpp"
#include "insd/ins/strapdown.hpp"

namespace insd::ins {

using Eigen::Matrix2d;
using Eigen::Vector2d;
using Eigen::Vector3d;

bool gnss_error_modelled(const InsParams& params) {
  return params.gnss_error_tau_s > 0.0 && params.gnss_error_sigma_m > 0.0;  // false for NaN
}

double gnss_fix_uere_m(const InsParams& params) {
  return gnss_error_modelled(params) ? params.gnss_white_uere_m : params.gnss_uere_m;
}

void initialise_gnss_error(ErrorStateFilter& kf, const InsParams& params, bool pos_equals_fix) {
  if (!gnss_error_modelled(params)) return;
  kf.x.gnss_error_ned_m.setZero();
  kf.p.block<3, kStates>(kGnssError, 0).setZero();
  kf.p.block<kStates, 3>(0, kGnssError).setZero();
  const double sh = params.gnss_error_sigma_m, sv = sh * params.gnss_vdop_per_hdop;
  const Vector3d var(sh * sh, sh * sh, sv * sv);
  for (int i = 0; i < 3; ++i) {
    kf.p(kGnssError + i, kGnssError + i) = var(i);
    if (pos_equals_fix) {
      kf.p(kPos + i, kPos + i) += var(i);
      kf.p(kPos + i, kGnssError + i) = kf.p(kGnssError + i, kPos + i) = -var(i);
    }
  }
}

UpdateResult update_gnss_position(ErrorStateFilter& kf, const InsParams& params,
                                  const GnssPositionMeasurement& z, double lag_s, int held) {
  const Vector3d meas = local_offset_ned(kf.x.nav, z.antenna.lat_rad, z.antenna.lon_rad,
                                         z.antenna.alt_m);
  Observation<3> op = observe_antenna_position(kf.x, kf.x.nav, params.lever_arm_m);
  if (gnss_error_modelled(params)) {
    op.predicted += kf.x.gnss_error_ned_m;
    op.h.block<3, 3>(0, kGnssError).setIdentity();
  }
  const Vector3d innov = meas - (op.predicted - kf.x.nav.v_ned_m_s * lag_s);
  if (z.has_alt) {
    const Vector3d var(z.var_h_m2, z.var_h_m2, z.var_v_m2);
    return kf.update<3>(innov, op.h, var.asDiagonal().toDenseMatrix(), params.gnss_gate_scale, held);
  }
  return kf.update<2>(innov.head<2>(), op.h.topRows<2>(), Matrix2d::Identity() * z.var_h_m2,
                      params.gnss_gate_scale, held);
}

UpdateResult update_gnss_velocity(ErrorStateFilter& kf, const InsParams& params,
                                  const GnssVelocityMeasurement& z, const Vector3d& gyro_rad_s,
                                  const Vector3d& accel_ned_m_s2, double lag_s, int held) {
  const double s2 = params.gnss_vel_noise_m_s * params.gnss_vel_noise_m_s;
  if (z.has_down) {
    // A receiver's vertical velocity is worse than its horizontal by about VDOP / HDOP.
    const Observation<3> ov = observe_antenna_velocity_ned(kf.x, gyro_rad_s, params.lever_arm_m);
    const Vector3d innov = Vector3d(z.v_ne_m_s.x(), z.v_ne_m_s.y(), z.v_down_m_s) -
                           (ov.predicted - accel_ned_m_s2 * lag_s);
    const double k = params.gnss_vdop_per_hdop;
    const Vector3d var(s2, s2, s2 * k * k);
    return kf.update<3>(innov, ov.h, var.asDiagonal().toDenseMatrix(), params.gnss_gate_scale, held);
  }
  const Observation<2> ov = observe_antenna_velocity_ne(kf.x, gyro_rad_s, params.lever_arm_m);
  const Vector2d innov = z.v_ne_m_s - (ov.predicted - accel_ned_m_s2.head<2>() * lag_s);
  return kf.update<2>(innov, ov.h, Matrix2d::Identity() * s2, params.gnss_gate_scale, held);
}

}  // namespace insd::ins
