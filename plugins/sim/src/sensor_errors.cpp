#include "insd/sim/sensor_errors.hpp"

#include <cmath>

namespace insd::sim {

double quantise(double x, double lsb) { return lsb > 0.0 ? lsb * std::round(x / lsb) : x; }

TriadErrorModel::TriadErrorModel(const TriadErrorParams& p, std::mt19937_64& rng) : p_(p) {
  for (int i = 0; i < 3; ++i) bias0_[i] = p_.bias_sigma * unit_(rng);
  for (int i = 0; i < 3; ++i) scale_[i] = p_.scale_sigma * unit_(rng);
}

Eigen::Vector3d TriadErrorModel::apply(const Eigen::Vector3d& ideal, double dt_s,
                                       std::mt19937_64& rng, bool& saturated) {
  saturated = false;
  Eigen::Vector3d y;
  const double rw_step = p_.bias_rw * std::sqrt(dt_s > 0.0 ? dt_s : 0.0);
  for (int i = 0; i < 3; ++i) {
    // Draws happen whether or not a term is zero, so enabling one error leaves the others'
    // random streams unchanged.
    bias_rw_[i] += rw_step * unit_(rng);
    const double noise = p_.noise_std * unit_(rng);
    double v = (1.0 + scale_[i]) * ideal[i] + bias0_[i] + bias_rw_[i] + noise;
    if (p_.range > 0.0 && std::abs(v) >= p_.range) {
      v = std::copysign(p_.range, v);
      saturated = true;
    }
    y[i] = quantise(v, p_.lsb);
  }
  return y;
}

}  // namespace insd::sim
