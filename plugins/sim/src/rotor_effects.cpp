#include "insd/sim/rotor_effects.hpp"

#include <cmath>
#include <numbers>

namespace insd::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

RotorEffects::RotorEffects(const RotorEffectParams& p, std::mt19937_64& rng) : p_(p) {
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  for (int i = 0; i < 3; ++i) accel_phase_rad_[i] = phase(rng);
  for (int i = 0; i < 3; ++i) gyro_phase_rad_[i] = phase(rng);
}

double RotorEffects::rotor_hz(double thrust_ratio) const {
  return p_.rotor_hz_hover * std::sqrt(thrust_ratio > 0.0 ? thrust_ratio : 0.0);
}

double RotorEffects::lpf_gain(double f_hz) const {
  if (!(p_.lpf_hz > 0.0)) return 1.0;
  const double x = f_hz / p_.lpf_hz;
  return 1.0 / std::sqrt(1.0 + x * x * x * x);  // second-order Butterworth
}

void RotorEffects::vibration(double thrust_ratio, double dt_s, std::mt19937_64& rng,
                             Eigen::Vector3d& accel_m_s2, Eigen::Vector3d& gyro_rad_s) {
  const double r = thrust_ratio > 0.0 ? thrust_ratio : 0.0;
  const double f_hz = rotor_hz(r);
  phase_rad_ = std::fmod(phase_rad_ + kTwoPi * f_hz * dt_s, kTwoPi);
  // Times exactly 1 without a low-pass: the samples are bit for bit the point-sampled ones.
  const double g = lpf_gain(f_hz);
  for (int i = 0; i < 3; ++i) {
    // Draws happen even when an amplitude is zero, so one option leaves the others' streams alone.
    const double na = unit_(rng), ng = unit_(rng);
    accel_m_s2[i] = r * (g * std::numbers::sqrt2 * p_.accel_sine_rms_m_s2[i] *
                             std::sin(phase_rad_ + accel_phase_rad_[i]) +
                         p_.accel_noise_m_s2 * na);
    gyro_rad_s[i] = r * (g * std::numbers::sqrt2 * p_.gyro_sine_rms_rad_s[i] *
                             std::sin(phase_rad_ + gyro_phase_rad_[i]) +
                         p_.gyro_noise_rad_s * ng);
  }
}

}  // namespace insd::sim
