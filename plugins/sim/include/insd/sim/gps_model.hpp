// The simulated GPS receiver (the seed's LS20031): true position and velocity plus errors.
//
// Position error: first-order Gauss-Markov per axis (N, E, D), e_k = phi e_{k-1} + sigma
// sqrt(1 - phi^2) w_k with phi = exp(-dt / tau), so each fix has the configured 1-sigma while
// consecutive fixes are correlated over tau, as a real receiver's multipath/atmosphere error is
// (tau = 0: white). Velocity error: white. The stationary process starts in its steady state.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "insd/navmath/wgs84.hpp"
#include "insd/records.hpp"

namespace insd::sim {

struct GpsParams {
  double horizontal_sigma_m = 2.5;
  double vertical_sigma_m = 4.0;
  double correlation_time_s = 5.0;
  double velocity_sigma_m_s = 0.1;
  double geoid_separation_m = 27.0;  // ellipsoid height - MSL height (the GGA geoid field)
  float hdop = 1.2f;
  std::uint8_t satellites = 8;
};

class GpsModel {
 public:
  GpsModel() = default;
  GpsModel(const GpsParams& p, const navmath::wgs84::Geodetic& origin, std::mt19937_64& rng);

  // One fix at sim time dt_s after the previous one from the true NED position and velocity.
  GnssFix fix(const Eigen::Vector3d& p_ned_m, const Eigen::Vector3d& v_ned_m_s, double dt_s,
              std::mt19937_64& rng);

 private:
  GpsParams p_{};
  navmath::wgs84::Geodetic origin_{};
  Eigen::Vector3d pos_error_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_m_ = Eigen::Vector3d::Zero();
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace insd::sim
