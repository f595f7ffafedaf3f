// The GNSS measurement updates of the INS/GNSS filter: the antenna's position and its velocity
// over ground, each compensated for the fix's age (`lag_s`: the fix describes the antenna at its
// epoch, that long before the newest IMU sample) and gated by the filter's chi-square test.
// One function per measurement model, so another aiding source is a file beside this one.
#pragma once

#include <Eigen/Core>

#include "insd/ins/error_state_filter.hpp"
#include "insd/ins/ins_params.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

struct GnssPositionMeasurement {
  navmath::wgs84::Geodetic antenna{};
  bool has_alt = false;    // without one, only north and east are updated
  double var_h_m2 = 0.0;   // per horizontal axis
  double var_v_m2 = 0.0;   // the geoid term of a sea-level altitude included
};

struct GnssVelocityMeasurement {
  Eigen::Vector2d v_ne_m_s = Eigen::Vector2d::Zero();
  bool has_down = false;   // a receiver that reports a vertical velocity (PUBX,00)
  double v_down_m_s = 0.0;
};

UpdateResult update_gnss_position(ErrorStateFilter& kf, const InsParams& params,
                                  const GnssPositionMeasurement& z, double lag_s);

// gyro_rad_s: the latest raw gyro (the lever arm's rotation); accel_ned_m_s2: the estimated
// acceleration over ground, which moves the fix's velocity on by the lag.
UpdateResult update_gnss_velocity(ErrorStateFilter& kf, const InsParams& params,
                                  const GnssVelocityMeasurement& z,
                                  const Eigen::Vector3d& gyro_rad_s,
                                  const Eigen::Vector3d& accel_ned_m_s2, double lag_s);

}  // namespace insd::ins
