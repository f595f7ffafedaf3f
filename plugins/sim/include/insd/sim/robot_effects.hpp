// What the robot's run can add to its rigid-body readings, for the seed-grade scenarios
// (plugins/sim/seed/): the drive motors' vibration, GNSS outages and magnet passes.
//
// Vibration: the multirotor's model (rotor_effects.hpp) at a constant ratio of 1 for the whole
// run (the motors are powered, at rest too), from the same `vibration_*` and `rotor_hz_hover` keys.
// GNSS outages: no fix inside a window, the receiver's error process runs on (as the multirotor's).
// Magnet pass: a magnet fixed in the world beside the path, whose field at the sensor rises and
// falls as sin^2 over each window to `magnet_field_ned_uT` (NED) at its middle, on top of the
// Earth's field (and through the vehicle's soft iron, as any external field).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "insd/sim/rotor_effects.hpp"

namespace insd::sim {

using TimeWindows = std::vector<std::pair<double, double>>;  // [start, end) in simulated time (s)

inline bool in_window(const TimeWindows& windows, double t_s) {
  for (const auto& [start, end] : windows) {
    if (t_s >= start && t_s < end) return true;
  }
  return false;
}

struct RobotEffectSettings {
  RotorEffectParams motors{};
  bool vibrating = false;  // any vibration amplitude non-zero
  TimeWindows gps_outages_s;
  TimeWindows magnet_passes_s;
  Eigen::Vector3d magnet_field_ned_uT = Eigen::Vector3d::Zero();

  // The magnets' field at t (NED, uT): zero outside every pass.
  Eigen::Vector3d magnet_ned_uT(double t_s) const;
};

}  // namespace insd::sim
