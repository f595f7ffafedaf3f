#include "insd/sim/wind_model.hpp"

#include <cmath>

#include "insd/sim/flight_plan.hpp"

namespace insd::sim {

WindModel::WindModel(const WindParams& p, std::mt19937_64& rng) : p_(p) {
  // Stationary start: x ~ N(0, 2 sigma^2); g | x from the joint stationary law of the cascade
  // (corr(x, g) = 1/sqrt(2) for equal time constants: var g = sigma^2, cov(x, g) = sigma^2).
  for (int i = 0; i < 3; ++i) {
    const double sigma = p_.gust_sigma_m_s[i];
    inner_[i] = std::sqrt(2.0) * sigma * unit_(rng);
    gust_[i] = 0.5 * inner_[i] + std::sqrt(0.5) * sigma * unit_(rng);
  }
}

void WindModel::step(double dt_s, std::mt19937_64& rng) {
  if (!(dt_s > 0.0) || !(p_.gust_time_s > 0.0)) return;
  const double phi = std::exp(-dt_s / p_.gust_time_s);
  for (int i = 0; i < 3; ++i) {
    const double sigma_x = std::sqrt(2.0) * p_.gust_sigma_m_s[i];
    const double x0 = inner_[i];
    inner_[i] = phi * x0 + sigma_x * std::sqrt(1.0 - phi * phi) * unit_(rng);
    // g' = (x - g)/tau with x taken as the step's mean (x0 + x1)/2: second order in dt.
    gust_[i] = phi * gust_[i] + (1.0 - phi) * 0.5 * (x0 + inner_[i]);
  }
}

double WindModel::layer(double h_m) const {
  if (!(p_.ground_layer_m > 0.0)) return 1.0;
  return smootherstep(h_m / p_.ground_layer_m);
}

double WindModel::layer_slope(double h_m) const {
  if (!(p_.ground_layer_m > 0.0)) return 0.0;
  return smootherstep_slope(h_m / p_.ground_layer_m) / p_.ground_layer_m;
}

Eigen::Vector3d WindModel::wind_ned_m_s(double h_m) const {
  return layer(h_m) * (p_.mean_ned_m_s + gust_);
}

Eigen::Vector3d WindModel::wind_rate_ned_m_s2(double h_m, double climb_m_s) const {
  const Eigen::Vector3d gust_rate =
      p_.gust_time_s > 0.0 ? Eigen::Vector3d((inner_ - gust_) / p_.gust_time_s)
                           : Eigen::Vector3d::Zero();
  return layer(h_m) * gust_rate + layer_slope(h_m) * climb_m_s * (p_.mean_ned_m_s + gust_);
}

}  // namespace insd::sim
