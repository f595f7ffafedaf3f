// The barometer model: the standard atmosphere, the rotor wash's static error (~v^2, at most ~0.1
// of the dynamic pressure), ground effect, weather drift and noise.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/sim/baro_model.hpp"

namespace insd::sim {
namespace {

TEST(BaroModel, StandardAtmosphereMatchesTheIcaoTable) {
  EXPECT_NEAR(isa_pressure_pa(0.0), 101325.0, 1e-9);
  EXPECT_NEAR(isa_pressure_pa(1000.0), 89874.6, 0.5);    // ICAO table
  EXPECT_NEAR(isa_pressure_pa(5000.0), 54019.9, 2.0);
  EXPECT_NEAR(isa_temperature_c(1000.0), 8.5, 1e-9);
  EXPECT_NEAR(isa_density_kg_m3(0.0), 1.2250, 1e-3);
  // Near the ground 1 m of height is ~12 Pa: the noise of 1-3 Pa is 0.1-0.25 m.
  EXPECT_NEAR(isa_pressure_pa(500.0) - isa_pressure_pa(501.0), 11.6, 0.2);
}

BaroParams quiet() {
  BaroParams p;
  p.noise_pa = 0.0;
  p.weather_sigma_pa_h = 0.0;
  p.temperature_noise_c = 0.0;
  return p;
}

TEST(BaroModel, RotorWashErrorGrowsWithAirspeedSquaredUpToATenthOfDynamicPressure) {
  std::mt19937_64 rng(1);
  BaroModel baro(quiet(), rng);
  BaroInputs in;
  in.height_msl_m = 500.0;
  in.height_agl_m = 50.0;
  in.thrust_ratio = 1.0;
  in.air_velocity_body_m_s = {5.0, 0.0, 0.0};
  const BaroReading r5 = baro.read(in, 0.02, rng);
  in.air_velocity_body_m_s = {10.0, 0.0, 0.0};
  const BaroReading r10 = baro.read(in, 0.02, rng);
  in.air_velocity_body_m_s = {0.0, -10.0, 0.0};
  const BaroReading side = baro.read(in, 0.02, rng);
  EXPECT_NEAR(r10.wash_pa / r5.wash_pa, 4.0, 1e-9);
  const double q10 = 0.5 * isa_density_kg_m3(500.0) * 100.0;
  EXPECT_LT(r10.wash_pa, 0.0);                      // the altitude reads high when flying fast
  EXPECT_LE(std::abs(r10.wash_pa), 0.1 * q10 + 1e-9);
  EXPECT_GT(std::abs(r10.wash_pa), 0.05 * q10);
  EXPECT_NEAR(side.wash_pa, r10.wash_pa, 1e-9);    // default coefficients: x and y alike, either way
  EXPECT_NEAR(r10.pressure_pa, r10.isa_pa + r10.wash_pa + r10.ground_pa, 1e-6);
}

TEST(BaroModel, GroundEffectRaisesPressureNearTheGroundWithTheMotorsOn) {
  std::mt19937_64 rng(1);
  BaroModel baro(quiet(), rng);
  BaroInputs in;
  in.height_msl_m = 500.0;
  in.thrust_ratio = 1.0;
  in.height_agl_m = 0.0;
  const double at_ground = baro.read(in, 0.02, rng).ground_pa;
  in.height_agl_m = 1.0;
  const double at_1m = baro.read(in, 0.02, rng).ground_pa;
  in.height_agl_m = 10.0;
  const double at_10m = baro.read(in, 0.02, rng).ground_pa;
  in.height_agl_m = 0.0;
  in.thrust_ratio = 0.0;
  const double motors_off = baro.read(in, 0.02, rng).ground_pa;
  EXPECT_NEAR(at_ground, 12.0, 1e-9);
  EXPECT_NEAR(at_1m, 12.0 * std::exp(-1.0), 1e-9);
  EXPECT_LT(at_10m, 1e-3);
  EXPECT_EQ(motors_off, 0.0);
}

TEST(BaroModel, NoiseAndWeatherDriftHaveTheirConfiguredSize) {
  BaroParams p;  // defaults: 1.5 Pa noise, 100 Pa/h weather trend
  std::mt19937_64 rng(3);
  BaroInputs in;
  in.height_msl_m = 500.0;
  double ss = 0.0;
  const int n = 20000;
  {
    BaroParams no_weather = p;
    no_weather.weather_sigma_pa_h = 0.0;
    BaroModel baro(no_weather, rng);
    for (int k = 0; k < n; ++k) {
      const BaroReading r = baro.read(in, 0.02, rng);
      ss += (r.pressure_pa - r.isa_pa) * (r.pressure_pa - r.isa_pa);
    }
  }
  EXPECT_NEAR(std::sqrt(ss / n), 1.5, 0.05);
  // Over an hour the weather moves the pressure by about its rate sigma (100 Pa = 1 hPa): many
  // independent hours (fresh models) to see the spread.
  double ss_hour = 0.0;
  const int hours = 200;
  for (int h = 0; h < hours; ++h) {
    BaroModel baro(p, rng);
    BaroReading r;
    for (int k = 0; k < 360; ++k) r = baro.read(in, 10.0, rng);
    ss_hour += r.weather_pa * r.weather_pa;
  }
  const double rms_hour_pa = std::sqrt(ss_hour / hours);
  EXPECT_GT(rms_hour_pa, 50.0);
  EXPECT_LT(rms_hour_pa, 120.0);
}

}  // namespace
}  // namespace insd::sim
