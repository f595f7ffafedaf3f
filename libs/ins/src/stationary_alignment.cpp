#include "insd/ins/stationary_alignment.hpp"

#include "insd/navmath/angles.hpp"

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

}  // namespace insd::ins
