// RK4 integration of a vehicle's heading and NED position from a motion plan's rates, shared by
// the robot's and the multirotor's truth models. Private to the sim plugin.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace insd::sim {

// Integrates (yaw, p) from t_s to target_s in equal RK4 steps of at most max_step_s, then sets
// t_s = target_s exactly (no drift from summing steps). derivative(t, yaw, d_yaw, d_p) gives
// d(yaw)/dt and d(p)/dt at time t for heading yaw.
template <typename Derivative>
void rk4_advance(double& t_s, double target_s, double max_step_s, double& yaw_rad, Eigen::Vector3d& p_ned_m,
                 const Derivative& derivative) {
  const double span = target_s - t_s;
  if (!(span > 0.0)) return;
  const int steps = static_cast<int>(std::ceil(span / max_step_s - 1e-9));
  const double h = span / steps;
  for (int i = 0; i < steps; ++i) {
    double k1y, k2y, k3y, k4y;
    Eigen::Vector3d k1p, k2p, k3p, k4p;
    derivative(t_s, yaw_rad, k1y, k1p);
    derivative(t_s + 0.5 * h, yaw_rad + 0.5 * h * k1y, k2y, k2p);
    derivative(t_s + 0.5 * h, yaw_rad + 0.5 * h * k2y, k3y, k3p);
    derivative(t_s + h, yaw_rad + h * k3y, k4y, k4p);
    yaw_rad += h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
    p_ned_m += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
    t_s += h;
  }
  t_s = target_s;
}

}  // namespace insd::sim
