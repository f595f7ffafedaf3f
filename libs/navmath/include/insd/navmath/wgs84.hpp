// WGS-84 geodesy for navigation: geodetic <-> ECEF <-> local NED, radii, normal gravity.
// Latitude/longitude in radians here (degrees in records and configs), heights ellipsoidal.
#pragma once

#include <Eigen/Core>

namespace insd::navmath::wgs84 {

inline constexpr double kA_m = 6378137.0;                   // semi-major axis
inline constexpr double kF = 1.0 / 298.257223563;           // flattening
inline constexpr double kB_m = kA_m * (1.0 - kF);           // semi-minor axis
inline constexpr double kE2 = kF * (2.0 - kF);              // first eccentricity squared
inline constexpr double kEarthRate_rad_s = 7.292115e-5;     // Earth's rotation rate
inline constexpr double kGm_m3_s2 = 3.986004418e14;         // gravitational constant x mass

struct Geodetic {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double alt_m = 0.0;  // above the ellipsoid
};

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g);
Geodetic geodetic_from_ecef(const Eigen::Vector3d& ecef_m);

// Rotation from ECEF to the local NED frame at (lat, lon).
Eigen::Matrix3d ned_from_ecef(double lat_rad, double lon_rad);

// Position of `p` in the NED frame tangent at `origin` (exact, through ECEF).
Eigen::Vector3d ned_from_geodetic(const Geodetic& origin, const Geodetic& p);
Geodetic geodetic_from_ned(const Geodetic& origin, const Eigen::Vector3d& ned_m);

// Meridian (north-south) and prime-vertical (east-west) radii of curvature.
double meridian_radius_m(double lat_rad);
double transverse_radius_m(double lat_rad);

// Normal gravity magnitude (Somigliana, with the free-air height correction), m/s^2.
double normal_gravity_m_s2(double lat_rad, double alt_m);

// Earth's rotation in NED at latitude lat.
Eigen::Vector3d earth_rate_ned(double lat_rad);

}  // namespace insd::navmath::wgs84
