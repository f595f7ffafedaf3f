#include "insd/navmath/wgs84.hpp"

#include <cmath>

namespace insd::navmath::wgs84 {

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g) {
  const double s = std::sin(g.lat_rad), c = std::cos(g.lat_rad);
  const double n = kA_m / std::sqrt(1.0 - kE2 * s * s);
  return {(n + g.alt_m) * c * std::cos(g.lon_rad), (n + g.alt_m) * c * std::sin(g.lon_rad),
          (n * (1.0 - kE2) + g.alt_m) * s};
}

Geodetic geodetic_from_ecef(const Eigen::Vector3d& e) {
  // Bowring's initial guess refined by a few fixed-point iterations: sub-millimetre anywhere
  // near the Earth's surface, and a bounded loop.
  const double p = std::hypot(e.x(), e.y());
  const double lon = std::atan2(e.y(), e.x());
  double lat = std::atan2(e.z(), p * (1.0 - kE2));
  double alt = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double s = std::sin(lat);
    const double n = kA_m / std::sqrt(1.0 - kE2 * s * s);
    alt = p / std::cos(lat) - n;
    if (std::abs(std::cos(lat)) < 1e-12) alt = std::abs(e.z()) - kB_m;
    lat = std::atan2(e.z(), p * (1.0 - kE2 * n / (n + alt)));
  }
  return {lat, lon, alt};
}

Eigen::Matrix3d ned_from_ecef(double lat_rad, double lon_rad) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double so = std::sin(lon_rad), co = std::cos(lon_rad);
  Eigen::Matrix3d r;
  r << -sl * co, -sl * so, cl,  //
      -so, co, 0.0,             //
      -cl * co, -cl * so, -sl;
  return r;
}

Eigen::Vector3d ned_from_geodetic(const Geodetic& origin, const Geodetic& p) {
  return ned_from_ecef(origin.lat_rad, origin.lon_rad) *
         (ecef_from_geodetic(p) - ecef_from_geodetic(origin));
}

Geodetic geodetic_from_ned(const Geodetic& origin, const Eigen::Vector3d& ned_m) {
  const Eigen::Vector3d ecef = ecef_from_geodetic(origin) +
                               ned_from_ecef(origin.lat_rad, origin.lon_rad).transpose() * ned_m;
  return geodetic_from_ecef(ecef);
}

double meridian_radius_m(double lat_rad) {
  const double s = std::sin(lat_rad);
  return kA_m * (1.0 - kE2) / std::pow(1.0 - kE2 * s * s, 1.5);
}

double transverse_radius_m(double lat_rad) {
  const double s = std::sin(lat_rad);
  return kA_m / std::sqrt(1.0 - kE2 * s * s);
}

double normal_gravity_m_s2(double lat_rad, double alt_m) {
  // Somigliana's closed form on the ellipsoid, then the second-order free-air correction.
  constexpr double kGammaEquator = 9.7803253359;
  constexpr double kK = 0.00193185265241;  // (b*gamma_p - a*gamma_e) / (a*gamma_e)
  constexpr double kM = 0.00344978650684;  // omega^2 a^2 b / GM
  const double s2 = std::sin(lat_rad) * std::sin(lat_rad);
  const double g0 = kGammaEquator * (1.0 + kK * s2) / std::sqrt(1.0 - kE2 * s2);
  return g0 * (1.0 - 2.0 / kA_m * (1.0 + kF + kM - 2.0 * kF * s2) * alt_m +
               3.0 / (kA_m * kA_m) * alt_m * alt_m);
}

Eigen::Vector3d earth_rate_ned(double lat_rad) {
  return {kEarthRate_rad_s * std::cos(lat_rad), 0.0, -kEarthRate_rad_s * std::sin(lat_rad)};
}

}  // namespace insd::navmath::wgs84
