#include "insd/ins/stationary_alignment.hpp"

#include <algorithm>
#include <cmath>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::ins {

LevelAndHeading align_stationary(const Eigen::Vector3d& f_mean_b, const Eigen::Vector3d& accel_bias,
                                 bool use_mag, const Eigen::Vector3d& mag_mean_b,
                                 double declination_rad) {
  LevelAndHeading out;
  out.level = level_from_specific_force(f_mean_b - accel_bias);
  if (use_mag) {
    out.yaw_rad = navmath::wrap_pi(
        tilt_compensated_heading(mag_mean_b, out.level.roll_rad, out.level.pitch_rad) +
        declination_rad);
    out.heading_known = true;
  }
  return out;
}

MagHeading mag_heading_of(const Eigen::Vector3d& mag_b, const RollPitch& level,
                          double declination_rad, const Eigen::Vector3d& ref_n,
                          double tilt_sigma_rad, double turned_rad, const MagHeadingLimits& lim) {
  MagHeading out;
  out.yaw_rad = navmath::wrap_pi(
      tilt_compensated_heading(mag_b, level.roll_rad, level.pitch_rad) + declination_rad);
  // The field levelled (heading zero): its horizontal part and its vertical one.
  const Eigen::Vector3d m_l = navmath::quat_from_euler(level.roll_rad, level.pitch_rad, 0.0) * mag_b;
  const double h = m_l.head<2>().norm();
  const double dip = std::atan2(m_l.z(), h);
  double var = lim.noise_rad * lim.noise_rad + turned_rad * turned_rad;
  const double tilt_part = tilt_sigma_rad * std::tan(std::min(std::abs(dip), 1.4));
  var += tilt_part * tilt_part;
  if (ref_n.allFinite()) {
    const FieldShape ref = field_shape(ref_n);
    const FieldShape now = field_shape(m_l);
    const double unknown_3sd_uT = 3.0 * lim.unknown_field_uT;
    if (std::abs(now.norm - ref.norm) > lim.norm_tolerance * ref.norm + unknown_3sd_uT ||
        std::abs(now.dip_rad - ref.dip_rad) > lim.dip_tolerance_rad + std::atan2(unknown_3sd_uT, ref.norm)) {
      return out;  // disturbed beyond the gate: no heading from it
    }
    const double h_ref = ref_n.head<2>().norm();
    const double d = std::hypot(h - h_ref, m_l.z() - ref_n.z());
    const double dist = std::atan2(d, h_ref);
    var += dist * dist;
  }
  if (lim.unknown_field_uT > 0.0) {
    // Across the horizontal field it turns the heading; nothing in one reading says how much.
    const double h_ref = ref_n.allFinite() ? ref_n.head<2>().norm() : h;
    const double unknown = std::atan2(lim.unknown_field_uT, std::max(h_ref, 1e-3));
    var += unknown * unknown;
  }
  out.usable = h > 0.0;
  out.sigma_rad = std::max(lim.floor_rad, std::sqrt(var));
  return out;
}

}  // namespace insd::ins
