// Shared by the two fits: the normalisation that keeps the algebraic design well conditioned,
// and the refusals both make before fitting.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "insd/calibration/point_cloud.hpp"

namespace insd::calibration::detail {

// p_normalised = (p - centre) / scale
struct Normalisation {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

// Identical or nearly identical readings: the device did not rotate. 0.05 uT is below one LSB of
// common magnetometers, so anything smaller is no rotation at all.
inline constexpr double kMinRmsRadius_uT = 0.05;

inline std::string fmt(double v, int precision = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace insd::calibration::detail
