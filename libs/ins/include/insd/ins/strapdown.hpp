// Strapdown mechanisation on WGS-84 in the local-level NED frame.
//
// The nominal ("whole") navigation solution that the error-state filter corrects: attitude q_nb
// (body -> NED), velocity over ground in NED, and geodetic position (lat, lon, ellipsoidal height).
// One step integrates bias-corrected body rates and specific force over dt, with normal gravity
// (Somigliana), Earth rate and transport rate. Coning and sculling are not compensated: at the
// 100-200 Hz of the supported IMUs and a ground vehicle's or small UAV's dynamics they are far
// below the sensor noise.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace insd::ins {

struct NavSolution {
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double alt_m = 0.0;  // above the ellipsoid
};

// The Earth's terms at a solution's position and velocity, all in NED.
struct EarthTerms {
  double rm_m = 0.0;                                       // meridian radius
  double rn_m = 0.0;                                       // transverse radius
  Eigen::Vector3d w_ie_n = Eigen::Vector3d::Zero();        // Earth rate
  Eigen::Vector3d w_en_n = Eigen::Vector3d::Zero();        // transport rate
  Eigen::Vector3d g_n = Eigen::Vector3d::Zero();           // normal gravity (down positive)
};

EarthTerms earth_terms(const NavSolution& s);

// One mechanisation step: w_ib_b and f_b are the bias-corrected body angular rate (rad/s, w.r.t.
// inertial space) and specific force (m/s^2), taken constant over dt_s.
void mechanise(NavSolution& s, const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& f_b,
               double dt_s);

// NED offset (metres) of the point (lat, lon, alt) from the solution's position, to first order in
// the curvilinear difference: the form the filter's position error uses. Exact enough for the
// offsets an update sees (metres to a few hundred metres).
Eigen::Vector3d local_offset_ned(const NavSolution& ref, double lat_rad, double lon_rad,
                                 double alt_m);

// Moves the solution's position by a small NED offset (the inverse of local_offset_ned).
void displace(NavSolution& s, const Eigen::Vector3d& d_ned_m);

}  // namespace insd::ins
