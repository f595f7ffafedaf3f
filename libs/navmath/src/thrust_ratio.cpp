#include "insd/navmath/thrust_ratio.hpp"

#include <algorithm>
#include <cmath>

namespace insd::navmath {

void ThrustRatio::update(double specific_force_z_m_s2, double gravity_m_s2, double dt_s, double tau_s) {
  if (!std::isfinite(specific_force_z_m_s2) || !(gravity_m_s2 > 0.0)) return;
  const double r = std::max(0.0, -specific_force_z_m_s2 / gravity_m_s2);
  if (!primed_) {
    set(r);
    return;
  }
  if (!(dt_s > 0.0)) return;
  ratio_ += dt_s / (std::max(tau_s, 0.0) + dt_s) * (r - ratio_);
}

}  // namespace insd::navmath
