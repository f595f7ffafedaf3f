// What the INS/GNSS filter is given, in its own terms (plain values, no runtime records): the
// site it runs at, a GNSS fix, and the estimate another estimator hands over on a failover.
// The adapter (ins_estimator.hpp) fills these from the runtime's records.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace insd::ins {

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// What is known of the site before the first sample (NaN: unknown).
struct InsSite {
  Eigen::Vector3d field_ned_uT = Eigen::Vector3d::Constant(kUnknown);  // reference field, NED
  double declination_rad = kUnknown;  // true heading = magnetic heading + declination
  double origin_lat_deg = kUnknown;   // fixed navigation origin (WGS-84)
  double origin_lon_deg = kUnknown;
  double origin_alt_m = kUnknown;     // above the ellipsoid
  double gnss_error_tau_s = kUnknown;   // the receiver's Gauss-Markov position error (SiteInfo)
  double gnss_error_sigma_m = kUnknown;
};

// One GNSS fix. Non-finite values count as absent whatever the flags say.
struct GnssInput {
  std::int64_t t_ns = 0;       // when the fix arrived, on the IMU's clock (CLOCK_MONOTONIC)
  std::int64_t latency_ns = -1;  // its epoch was this long before t_ns (-1: unknown, gnss_latency_s)
  bool has_position = false;   // the receiver says it has a fix (2-D or 3-D)
  bool is_3d = false;          // its altitude is usable
  double lat_deg = kUnknown;   // WGS-84
  double lon_deg = kUnknown;
  double alt_hae_m = kUnknown;  // above the ellipsoid
  double alt_msl_m = kUnknown;  // above mean sea level (geoid separation unknown)
  double hdop = kUnknown;
  double vdop = kUnknown;
  bool has_velocity = false;   // speed and course over ground
  double speed_m_s = kUnknown;
  double course_deg = kUnknown;  // from true north, clockwise
  bool has_vel_down = false;   // vertical velocity (positive down)
  double vel_down_m_s = kUnknown;
};

// Another estimator's estimate to start from (failover). Absent parts are NaN or not valid.
struct InsHandover {
  bool attitude_valid = false;
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body FRD -> NED
  bool heading_valid = false;
  bool velocity_valid = false;
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Constant(kUnknown);
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Constant(kUnknown);
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Constant(kUnknown);
  double origin_lat_deg = kUnknown;
  double origin_lon_deg = kUnknown;
  double origin_alt_m = kUnknown;
  bool position_valid = false;
  double lat_deg = kUnknown;
  double lon_deg = kUnknown;
  double alt_m = kUnknown;
  Eigen::Vector3d pos_var_m2 = Eigen::Vector3d::Constant(kUnknown);  // N, E, D
};

}  // namespace insd::ins
