#include "insd/sim/gps_model.hpp"

#include <cmath>

#include "insd/navmath/angles.hpp"

namespace insd::sim {

GpsModel::GpsModel(const GpsParams& p, const navmath::wgs84::Geodetic& origin,
                   std::mt19937_64& rng)
    : p_(p), origin_(origin) {
  sigma_m_ = {p_.horizontal_sigma_m, p_.horizontal_sigma_m, p_.vertical_sigma_m};
  for (int i = 0; i < 3; ++i) pos_error_m_[i] = sigma_m_[i] * unit_(rng);
}

GnssFix GpsModel::fix(const Eigen::Vector3d& p_ned_m, const Eigen::Vector3d& v_ned_m_s,
                      double dt_s, std::mt19937_64& rng) {
  const double phi =
      p_.correlation_time_s > 0.0 ? std::exp(-dt_s / p_.correlation_time_s) : 0.0;
  const double drive = std::sqrt(1.0 - phi * phi);
  for (int i = 0; i < 3; ++i) {
    pos_error_m_[i] = phi * pos_error_m_[i] + sigma_m_[i] * drive * unit_(rng);
  }
  Eigen::Vector3d v = v_ned_m_s;
  for (int i = 0; i < 3; ++i) v[i] += p_.velocity_sigma_m_s * unit_(rng);

  const navmath::wgs84::Geodetic g =
      navmath::wgs84::geodetic_from_ned(origin_, p_ned_m + pos_error_m_);
  GnssFix f;
  f.lat_deg = navmath::rad_to_deg(g.lat_rad);
  f.lon_deg = navmath::rad_to_deg(g.lon_rad);
  f.alt_hae_m = g.alt_m;
  f.alt_msl_m = g.alt_m - p_.geoid_separation_m;
  f.speed_m_s = std::hypot(v.x(), v.y());
  double course = navmath::rad_to_deg(std::atan2(v.y(), v.x()));
  if (course < 0.0) course += 360.0;
  f.course_deg = course;
  f.hdop = p_.hdop;
  f.fix_type = FixType::k3D;
  f.gga_quality = 1;
  f.satellites = p_.satellites;
  f.flags = kGnssHasVelocity | kGnssHasUtcDate;
  return f;
}

}  // namespace insd::sim
