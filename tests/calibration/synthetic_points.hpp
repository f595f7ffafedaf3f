// Synthetic magnetometer readings for the tests: true field vectors of a fixed magnitude in
// chosen directions, distorted exactly as the runtime's model undoes them,
//   raw = S^-1 * field + offset (+ noise),
// so a fit that recovers (offset, S) maps them back to the sphere.
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Core>
#include <Eigen/LU>

#include "insd/calibration/point_cloud.hpp"

namespace insd::calibration::synth {

struct Distortion {
  Eigen::Vector3d offset_uT{12.1, -8.4, 20.3};
  Eigen::Matrix3d soft_iron = (Eigen::Matrix3d() << 0.95, 0.04, -0.02,
                                                   0.04, 1.08, 0.03,
                                                   -0.02, 0.03, 0.90).finished();
};

// Directions over a band of elevations [min_el, max_el] (deg) and all azimuths (a full sphere
// for -90..90).
inline Points distorted_points(const Distortion& d, double field_uT, std::size_t n, double noise_uT,
                               double min_el_deg = -90.0, double max_el_deg = 90.0,
                               unsigned random_seed = 7) {
  std::mt19937 rng(random_seed);
  std::uniform_real_distribution<double> az(0.0, 2.0 * std::numbers::pi);
  const double zmin = std::sin(min_el_deg * std::numbers::pi / 180.0);
  const double zmax = std::sin(max_el_deg * std::numbers::pi / 180.0);
  std::uniform_real_distribution<double> zdist(zmin, zmax);  // uniform in z = uniform in area
  std::normal_distribution<double> noise(0.0, noise_uT);
  const Eigen::Matrix3d distortion = d.soft_iron.inverse();
  Points out;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = zdist(rng), a = az(rng), r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d field = field_uT * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
    Eigen::Vector3d raw = distortion * field + d.offset_uT;
    if (noise_uT > 0.0) raw += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    out.push_back(raw);
  }
  return out;
}

}  // namespace insd::calibration::synth
