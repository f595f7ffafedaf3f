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

}  // namespace insd::ins
