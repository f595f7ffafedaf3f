// The simulated wind in NED: a mean wind plus gusts, weakened near the ground.
//
//   w_n(t, h) = s(h / h_layer) (w_mean + g(t))
//
// g: per axis a second-order Gauss-Markov process, white noise through two first-order lags of
// the same time constant tau (x' = -x/tau + sqrt(2/tau) sigma_x xi, g' = (x - g)/tau, with
// sigma_x = sqrt(2) sigma so that g's stationary 1-sigma is sigma). Unlike a first-order process
// (or Dryden's longitudinal filter) g is differentiable, so the attitude that follows the drag it
// causes has a body rate, as a real airframe's (whose rotor and body inertia filter the gust) has.
// s(): quintic smootherstep over the first h_layer metres above the take-off point, a crude
// surface boundary layer: on the ground the vehicle feels no wind, so lift-off is continuous.
// The process starts in its stationary state; every draw comes from the caller's generator.
#pragma once

#include <random>

#include <Eigen/Core>

namespace insd::sim {

struct WindParams {
  Eigen::Vector3d mean_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_sigma_m_s = Eigen::Vector3d::Zero();  // per NED axis
  double gust_time_s = 3.0;
  double ground_layer_m = 3.0;  // 0: the full wind down to the ground
};

class WindModel {
 public:
  WindModel() = default;
  WindModel(const WindParams& p, std::mt19937_64& rng);

  // Advances the gust process by dt_s.
  void step(double dt_s, std::mt19937_64& rng);
  // Wind and its time derivative along the trajectory at height h_m above the ground under it
  // climbing at climb_m_s (dh/dt).
  Eigen::Vector3d wind_ned_m_s(double h_m) const;
  Eigen::Vector3d wind_rate_ned_m_s2(double h_m, double climb_m_s) const;
  const Eigen::Vector3d& gust_m_s() const { return gust_; }

 private:
  double layer(double h_m) const;
  double layer_slope(double h_m) const;  // d(layer)/dh (1/m)

  WindParams p_{};
  Eigen::Vector3d inner_ = Eigen::Vector3d::Zero();  // x: the first lag's output
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();   // g
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace insd::sim
