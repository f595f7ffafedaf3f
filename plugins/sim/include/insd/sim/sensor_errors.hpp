// Error models of the simulated MEMS sensors (one per triad), applied to ideal readings.
//
//   y = (1 + s) .* x + b0 + b_rw(t) + n,   then clipped to +-range and rounded to the LSB
//
// s: per-axis scale-factor error, drawn once; b0: turn-on bias, drawn once; b_rw: bias random
// walk, b_rw += sigma_rw * sqrt(dt) * N(0,1) per sample; n: white noise of std `noise_std` per
// sample. For a noise density d (unit/sqrt(Hz)) sampled at f Hz the per-sample std is
// d * sqrt(f) (the usual discrete equivalent, as in Kalibr and gnss-ins-sim).
//
// Everything is drawn from the caller's generator in a fixed order, so a random_seed reproduces a run
// bit for bit. No allocation after construction.
#pragma once

#include <random>

#include <Eigen/Core>

namespace insd::sim {

struct TriadErrorParams {
  double noise_std = 0.0;     // white noise, per sample (unit)
  double bias_sigma = 0.0;    // turn-on bias, 1-sigma per axis (unit)
  double bias_rw = 0.0;       // bias random walk (unit / sqrt(s))
  double scale_sigma = 0.0;   // scale-factor error, 1-sigma (fraction)
  double lsb = 0.0;           // quantisation step (unit), 0 = none
  double range = 0.0;         // full scale (+-unit), 0 = unlimited
};

class TriadErrorModel {
 public:
  TriadErrorModel() = default;
  // Draws the turn-on bias and scale factors from `rng`.
  TriadErrorModel(const TriadErrorParams& p, std::mt19937_64& rng);

  // Corrupts one ideal reading taken dt_s after the previous one; sets `saturated` when any axis
  // hit the full scale.
  Eigen::Vector3d apply(const Eigen::Vector3d& ideal, double dt_s, std::mt19937_64& rng,
                        bool& saturated);

  const Eigen::Vector3d& turn_on_bias() const { return bias0_; }
  const Eigen::Vector3d& scale_error() const { return scale_; }

 private:
  TriadErrorParams p_{};
  Eigen::Vector3d bias0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_rw_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_ = Eigen::Vector3d::Zero();
  std::normal_distribution<double> unit_{0.0, 1.0};
};

// Rounds to the nearest multiple of lsb (lsb <= 0: unchanged).
double quantise(double x, double lsb);

}  // namespace insd::sim
