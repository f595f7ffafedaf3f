#include "insd/sim/baro_model.hpp"

#include <cmath>

#include "insd/navmath/atmosphere.hpp"

namespace insd::sim {

namespace {

// The standard atmosphere's constants are navmath's (the fusion in libs/ins uses the same ones).
constexpr double kP0_pa = navmath::isa::kSeaLevelPressure_pa;
constexpr double kT0_k = navmath::isa::kSeaLevelTemperature_k;
constexpr double kLapse_k_m = navmath::isa::kLapseRate_k_m;
constexpr double kG0_m_s2 = navmath::isa::kStandardGravity_m_s2;
constexpr double kMolarMass_kg_mol = navmath::isa::kMolarMassAir_kg_mol;
constexpr double kGasConstant_j_mol_k = navmath::isa::kGasConstant_j_mol_k;
constexpr double kAirGasConstant_j_kg_k = kGasConstant_j_mol_k / kMolarMass_kg_mol;
constexpr double kExponent = kG0_m_s2 * kMolarMass_kg_mol / (kGasConstant_j_mol_k * kLapse_k_m);

}  // namespace

double isa_temperature_c(double h, double dt_c) { return kT0_k + dt_c - kLapse_k_m * h - 273.15; }

double isa_pressure_pa(double h, double dp_pa, double dt_c) {
  const double t0 = kT0_k + dt_c;
  return (kP0_pa + dp_pa) * std::pow(1.0 - kLapse_k_m * h / t0, kExponent);
}

double isa_density_kg_m3(double h, double dp_pa, double dt_c) {
  return isa_pressure_pa(h, dp_pa, dt_c) / (kAirGasConstant_j_kg_k * (isa_temperature_c(h, dt_c) + 273.15));
}

BaroModel::BaroModel(const BaroParams& p, std::mt19937_64& rng) : p_(p) {
  // The weather trend starts in its stationary state: a rate drawn from its law, no offset yet.
  weather_rate_pa_s_ = p_.weather_sigma_pa_h / 3600.0 * unit_(rng);
}

BaroReading BaroModel::read(const BaroInputs& in, double dt_s, std::mt19937_64& rng) {
  if (dt_s > 0.0 && p_.weather_time_s > 0.0) {
    const double phi = std::exp(-dt_s / p_.weather_time_s);
    const double rate0 = weather_rate_pa_s_;
    weather_rate_pa_s_ = phi * rate0 + p_.weather_sigma_pa_h / 3600.0 * std::sqrt(1.0 - phi * phi) * unit_(rng);
    weather_pa_ += 0.5 * (rate0 + weather_rate_pa_s_) * dt_s;
  }
  BaroReading r;
  r.isa_pa = isa_pressure_pa(in.height_msl_m, p_.sea_level_offset_pa, p_.temperature_offset_c);
  r.weather_pa = weather_pa_;
  const double rho = isa_density_kg_m3(in.height_msl_m, p_.sea_level_offset_pa, p_.temperature_offset_c);
  for (int i = 0; i < 3; ++i) {
    const double v = in.air_velocity_body_m_s[i];
    r.wash_pa += p_.wash_coef[i] * 0.5 * rho * v * v;
  }
  const double thrust = in.thrust_ratio > 0.0 ? in.thrust_ratio : 0.0;
  const double agl = in.height_agl_m > 0.0 ? in.height_agl_m : 0.0;
  r.ground_pa = p_.ground_height_m > 0.0 ? p_.ground_pa * thrust * std::exp(-agl / p_.ground_height_m) : 0.0;
  r.pressure_pa = r.isa_pa + r.weather_pa + r.wash_pa + r.ground_pa + p_.noise_pa * unit_(rng);
  r.temperature_c = isa_temperature_c(in.height_msl_m, p_.temperature_offset_c) + p_.temperature_noise_c * unit_(rng);
  return r;
}

}  // namespace insd::sim
