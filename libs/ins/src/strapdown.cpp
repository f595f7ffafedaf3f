#include "insd/ins/strapdown.hpp"

#include <cmath>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

namespace wgs84 = navmath::wgs84;

EarthTerms earth_terms(const NavSolution& s) {
  EarthTerms e;
  e.rm_m = wgs84::meridian_radius_m(s.lat_rad);
  e.rn_m = wgs84::transverse_radius_m(s.lat_rad);
  e.w_ie_n = wgs84::earth_rate_ned(s.lat_rad);
  const double vn = s.v_ned_m_s.x(), ve = s.v_ned_m_s.y();
  const double rn_h = e.rn_m + s.alt_m, rm_h = e.rm_m + s.alt_m;
  e.w_en_n = {ve / rn_h, -vn / rm_h, -ve * std::tan(s.lat_rad) / rn_h};
  e.g_n = {0.0, 0.0, wgs84::normal_gravity_m_s2(s.lat_rad, s.alt_m)};
  return e;
}

void mechanise(NavSolution& s, const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& f_b,
               double dt_s) {
  const EarthTerms e = earth_terms(s);
  const Eigen::Vector3d w_in_n = e.w_ie_n + e.w_en_n;

  // Specific force rotated with the attitude at mid-step (half the body rotation applied).
  const Eigen::Quaterniond q_mid = s.q_nb * navmath::quat_exp(0.5 * dt_s * w_ib_b);
  const Eigen::Vector3d f_n = q_mid * f_b;

  // Attitude: body rotation on the right, navigation-frame rotation on the left.
  s.q_nb = navmath::quat_exp(-dt_s * w_in_n) * s.q_nb * navmath::quat_exp(dt_s * w_ib_b);
  s.q_nb.normalize();

  // Velocity: specific force + gravity - Coriolis and transport terms.
  const Eigen::Vector3d v_old = s.v_ned_m_s;
  const Eigen::Vector3d a_n = f_n + e.g_n - (2.0 * e.w_ie_n + e.w_en_n).cross(v_old);
  s.v_ned_m_s = v_old + a_n * dt_s;

  // Position: trapezoidal velocity over the step.
  const Eigen::Vector3d v_mid = 0.5 * (v_old + s.v_ned_m_s);
  s.lat_rad += v_mid.x() / (e.rm_m + s.alt_m) * dt_s;
  s.lon_rad += v_mid.y() / ((e.rn_m + s.alt_m) * std::cos(s.lat_rad)) * dt_s;
  s.alt_m -= v_mid.z() * dt_s;
}

Eigen::Vector3d local_offset_ned(const NavSolution& ref, double lat_rad, double lon_rad,
                                 double alt_m) {
  const double rm = wgs84::meridian_radius_m(ref.lat_rad);
  const double rn = wgs84::transverse_radius_m(ref.lat_rad);
  const double dlon = navmath::wrap_pi(lon_rad - ref.lon_rad);
  return {(lat_rad - ref.lat_rad) * (rm + ref.alt_m),
          dlon * (rn + ref.alt_m) * std::cos(ref.lat_rad), -(alt_m - ref.alt_m)};
}

void displace(NavSolution& s, const Eigen::Vector3d& d_ned_m) {
  const double rm = wgs84::meridian_radius_m(s.lat_rad);
  const double rn = wgs84::transverse_radius_m(s.lat_rad);
  const double lat0 = s.lat_rad, alt0 = s.alt_m;
  s.lat_rad = lat0 + d_ned_m.x() / (rm + alt0);
  s.lon_rad = navmath::wrap_pi(s.lon_rad + d_ned_m.y() / ((rn + alt0) * std::cos(lat0)));
  s.alt_m = alt0 - d_ned_m.z();
}

}  // namespace insd::ins
