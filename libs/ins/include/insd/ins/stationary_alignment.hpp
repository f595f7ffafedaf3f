// Stationary alignment: roll and pitch of a vehicle that stands still, from its mean specific
// force (gravity's reaction), and its heading from the tilt-compensated magnetometer where one
// is used. At a clean rest the rest detector's window mean is that gravity estimate.
//
// A value type: nothing allocates, a reset is `= {}`.
#pragma once

#include <Eigen/Core>

#include "insd/ins/alignment.hpp"

namespace insd::ins {

struct LevelAndHeading {
  RollPitch level{};
  bool heading_known = false;  // a magnetometer gave the heading
  double yaw_rad = 0.0;        // from true north (declination added); 0 while not known
};

// Roll and pitch from the mean specific force f_mean_b (FRD body) with the accelerometer bias
// removed (a bias already known: seeded from an earlier run), and the heading of the mean field
// mag_mean_b when use_mag (declination_rad added, wrapped to +-pi).
LevelAndHeading align_stationary(const Eigen::Vector3d& f_mean_b_m_s2,
                                 const Eigen::Vector3d& accel_bias_m_s2, bool use_mag,
                                 const Eigen::Vector3d& mag_mean_b, double declination_rad);

// The heading of a mean field mag_mean_b (FRD body) at the given level, and its honest 1-sigma.
// The reading's own noise (noise_rad) adds to what the level says of the field:
//   - a disturbance (a magnet, the motors' field): where the site's field is known, the levelled
//     field's horizontal and vertical parts against the reference's show a disturbance of size d
//     at least, which can turn the heading by up to atan(d / H) (H: the reference's horizontal
//     field); one beyond the gate (norm_tolerance of the norm, dip_tolerance_rad of the dip)
//     makes the field unusable for a heading;
//   - the tilt's own error tilt_sigma_rad, which the levelling turns into tan(dip) times as much
//     heading;
//   - turned_rad: how far the body turned while the field was averaged;
//   - unknown_field_uT: the 1-sigma of a field the reading may carry that nothing has measured yet
//     (a multirotor's motors before their field is learnt, issue 17): it widens the gate by three
//     times itself and turns the heading by up to atan(it / H).
// Never below floor_rad (the configured align_heading_sigma_deg). field_ref_ned_uT may be NaN.
struct MagHeading {
  bool usable = false;
  double yaw_rad = 0.0;
  double sigma_rad = 0.0;
};
struct MagHeadingLimits {
  double noise_rad = 0.0;
  double floor_rad = 0.0;
  double norm_tolerance = 0.15;
  double dip_tolerance_rad = 0.087;
  double unknown_field_uT = 0.0;
};
MagHeading mag_heading_of(const Eigen::Vector3d& mag_mean_b, const RollPitch& level,
                          double declination_rad, const Eigen::Vector3d& field_ref_ned_uT,
                          double tilt_sigma_rad, double turned_rad, const MagHeadingLimits& lim);

}  // namespace insd::ins
