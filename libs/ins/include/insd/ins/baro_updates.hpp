// The barometer's measurement update of the INS/GNSS filter: barometric height = the IMU's
// ellipsoidal height + an offset state (error state kBaroOffset, error_state.hpp).
//
// The offset holds everything that separates the standard atmosphere's pressure altitude from the
// ellipsoid: the geoid, the day's sea-level pressure and temperature, and the weather's slow drift
// (a random walk). GNSS ties it to the ellipsoid; between fixes and through an outage the
// barometer carries the vertical. Each update takes the mean of the samples since the last one
// (the sensor's noise averaged down) and compares it with the state at the samples' mean time.
#pragma once

#include <cstdint>

#include "insd/ins/error_state_filter.hpp"

namespace insd::ins {

// Pressure altitude (m) of a static pressure in the ICAO standard atmosphere (troposphere) whose
// sea-level temperature is 15 C + temperature_offset_k: the height at which such a day has this
// pressure. Its offset from the ellipsoidal height (the day's sea-level pressure, the geoid) is
// the filter's to learn; the temperature is not, because it scales heights (1 % per 3 K): a hot
// day's 30 m climb reads 32 m with the standard day's 15 C.
double pressure_altitude_m(double pressure_pa, double temperature_offset_k = 0.0);

// The temperature offset from the standard day that makes the air at pressure_pa as warm as
// air_temperature_c, 0 when the
// temperature is not plausible air (outside -60..+60 C, not finite). The barometer's die
// temperature stands in for the air's: a few kelvin warmer, a fraction of a percent of scale.
double temperature_offset_k(double pressure_pa, double air_temperature_c);

// The mean of the barometric heights since the last update, and when they were taken.
struct BaroBlock {
  double sum_h_m = 0.0;
  double sum_t_s = 0.0;  // sample times relative to t0_ns
  int n = 0;
  std::int64_t t0_ns = 0;

  void add(std::int64_t t_ns, double h_m);
  double mean_h_m() const { return sum_h_m / n; }
  std::int64_t mean_t_ns() const;
  void clear() { *this = BaroBlock{}; }
};

// 1-sigma of one averaged barometric height: the sensor and turbulence (noise_m), plus the rotor
// wash's static-pressure error, wash_coef x the dynamic pressure, at the estimated horizontal
// speed (the airspeed is not known: the wind is not estimated here). In metres of height:
// wash_coef x v^2 / (2 g).
double baro_sigma_m(double noise_m, double wash_coef, double horizontal_speed_m_s);

// Starts the offset from a barometric height h_m: offset = h - alt, whose error is the height
// error's (a fully correlated start), plus the measurement's own variance var_m2.
void initialise_baro_offset(ErrorStateFilter& kf, double h_m, double var_m2);

// The filter's barometric height (alt + offset: what the barometer would read without the rotor
// wash, the frame of the height above take-off) and its variance.
double baro_height_m(const FullState& x);
double baro_height_var_m2(const StateMat& p);

// The rotor wash (error state kBaroWash): the static pressure is raised by c_x q_x + c_y q_y, with
// q_i = rho v_i^2 / 2 the dynamic pressure of the airspeed along body axis i (the INS velocity less
// the wind states), so the barometric height reads -(c_x v_x^2 + c_y v_y^2) / (2 g) off: the
// simulator's model (plugins/sim baro_model.cpp) and PX4 EKF2's static-pressure coefficients.
// The coefficients are learnt from the barometer against the INS's vertical while the airspeed
// changes (a climb does not look like a speed change: the accelerometer says which it was).
// baro_wash_per_coef_m: the height error per unit coefficient, body x and y (m);
// baro_wash_height_m: the current coefficients' height error (m).
Eigen::Vector2d baro_wash_per_coef_m(const FullState& x);
double baro_wash_height_m(const FullState& x);
// Opens the coefficients' covariance to sigma (1-sigma, unitless) the first time a barometer is
// seen; a later call (the offset restarted) keeps what was learnt. sigma 0: never learnt.
void initialise_baro_wash(ErrorStateFilter& kf, double sigma);

// One update with an averaged barometric height h_m taken lag_s before the newest IMU sample:
// predicted as baro_height_m + baro_wash_height_m.
UpdateResult update_baro_height(ErrorStateFilter& kf, double h_m, double var_m2, double lag_s);

}  // namespace insd::ins
