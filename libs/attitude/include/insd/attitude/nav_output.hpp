// Filling a NavState from an attitude estimate: one place for the Euler angles and the name field,
// shared by the estimator plugins. Validity and health bits are the caller's: only it knows what
// its filter has seen.
#pragma once

#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/records.hpp"

namespace insd::attitude {

// Writes q_nb, euler_rad (ZYX), rate and gyro bias; leaves the other fields alone.
void fill_attitude(NavState& out, const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& rate_rad_s,
                   const Eigen::Vector3d& gyro_bias_rad_s);

// Copies the plugin name into NavState::estimator (truncated, always terminated).
void set_estimator_name(NavState& out, std::string_view name);

// The timing of a sensor stream: the sample time from consecutive stamps, the nominal one when
// the gap is not usable (first sample, a stamp going backwards, a long loss).
struct SampleClock {
  std::int64_t last_t_ns = 0;
  bool primed = false;
  // Returns the dt (s) to use for a sample stamped t_ns; negative when the sample must be dropped
  // (timestamp not after the previous one).
  double step(std::int64_t t_ns, double nominal_dt_s, double max_dt_s);
};

}  // namespace insd::attitude
