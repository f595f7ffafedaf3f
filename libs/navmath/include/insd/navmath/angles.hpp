// Angle units and wrapping. Radians inside insd; degrees only at the edges.
#pragma once

#include <cmath>
#include <numbers>

namespace insd::navmath {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

constexpr double deg_to_rad(double deg) { return deg * kDegToRad; }
constexpr double rad_to_deg(double rad) { return rad * kRadToDeg; }

// Wraps an angle into (-pi, pi].
inline double wrap_pi(double a_rad) {
  double w = std::remainder(a_rad, 2.0 * std::numbers::pi);
  if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
  return w;
}

}  // namespace insd::navmath
