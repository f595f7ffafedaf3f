// The simulated barometer (MS5611 / BMP280 class on a small multirotor): what its pressure and
// temperature readings are at a given height, airspeed and height above the ground.
//
//   p = p_ISA(h_msl) + dp_weather(t) + dp_wash + dp_ground + n
//   p_ISA(h) = p0 (1 - L h / T0)^(g0 M / (R L))   (ICAO standard atmosphere, troposphere;
//              p0 = 101325 Pa + the site's offset, T0 = 288.15 K + the site's offset)
//   dp_weather: the weather's pressure trend, a random walk in rate: its rate is a first-order
//              Gauss-Markov process of 1-sigma `weather_sigma_pa_h` (Pa/h; 100 Pa/h = 1 hPa/h,
//              a front passing) and correlation time `weather_time_s`
//   dp_wash:   the static-pressure error of the rotor wash and the airframe: per body axis
//              coef_i * 1/2 rho v_air,i^2 with v_air = R^T (v - w), the same either way along an
//              axis; PX4 EKF2 models the same (EKF2_PCOEF_XP/XN/YP/YN/Z, which may differ between
//              + and - directions), |coef| up to ~0.1 (a negative coefficient lowers the static
//              pressure: the altitude reads high when flying fast)
//   dp_ground: ground effect at take-off and landing: the rotor wash trapped under the vehicle
//              raises the static pressure by ground_pa * r * exp(-h_agl / ground_height_m)
//              (r = thrust ratio), an altitude that reads low near the ground
//   n:         white noise, `noise_pa` per sample (MS5611 at OSR 4096: ~1.2 Pa rms)
//   temperature: ISA at h plus the site's offset, plus `temperature_noise_c` white noise.
// multirotor_source.cpp samples it at MultirotorSettings::baro_rate_hz on a random stream of its
// own (so the other sensors' noise is what it was before the barometer) and pushes BaroSample.
#pragma once

#include <random>

#include <Eigen/Core>

namespace insd::sim {

struct BaroParams {
  double sea_level_offset_pa = 0.0;        // the day's QNH - 101325 Pa
  double temperature_offset_c = 0.0;       // the day's sea-level temperature - 15 C
  double noise_pa = 1.5;
  double weather_sigma_pa_h = 100.0;
  double weather_time_s = 3600.0;
  Eigen::Vector3d wash_coef = Eigen::Vector3d(-0.08, -0.08, 0.0);  // body x, y, z
  double ground_pa = 12.0;
  double ground_height_m = 1.0;
  double temperature_noise_c = 0.05;
};

struct BaroInputs {
  double height_msl_m = 0.0;
  double height_agl_m = 0.0;
  Eigen::Vector3d air_velocity_body_m_s = Eigen::Vector3d::Zero();  // R^T (v - w)
  double thrust_ratio = 0.0;
};

struct BaroReading {
  double pressure_pa = 0.0;
  double temperature_c = 0.0;
  // The parts, for tests and for anyone checking an estimator's baro model against the truth.
  double isa_pa = 0.0, weather_pa = 0.0, wash_pa = 0.0, ground_pa = 0.0;
};

// ICAO standard atmosphere (troposphere, h < 11 km) with the day's offsets.
double isa_pressure_pa(double height_msl_m, double sea_level_offset_pa = 0.0,
                       double temperature_offset_c = 0.0);
double isa_temperature_c(double height_msl_m, double temperature_offset_c = 0.0);
double isa_density_kg_m3(double height_msl_m, double sea_level_offset_pa = 0.0,
                         double temperature_offset_c = 0.0);

class BaroModel {
 public:
  BaroModel() = default;
  BaroModel(const BaroParams& p, std::mt19937_64& rng);

  // One reading dt_s after the previous one.
  BaroReading read(const BaroInputs& in, double dt_s, std::mt19937_64& rng);

 private:
  BaroParams p_{};
  double weather_pa_ = 0.0;
  double weather_rate_pa_s_ = 0.0;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace insd::sim
