// The multirotor's part of the sim source's settings (read by configure_multirotor()).
#pragma once

#include <utility>
#include <vector>

#include "insd/sim/baro_model.hpp"
#include "insd/sim/flight_plan.hpp"
#include "insd/sim/robot_effects.hpp"
#include "insd/sim/rotor_effects.hpp"
#include "insd/sim/wind_model.hpp"

namespace insd::sim {

struct MultirotorSettings {
  std::vector<FlightSegment> segments;
  double drag_1_s = 0.3;
  WindParams wind{};
  RotorEffectParams rotor{};
  double gps_white_m = 0.0, gps_alt_white_m = 0.0;
  TimeWindows gps_outages_s;  // [start, end) in simulated time
  // The barometer (baro_model.hpp), sampled at IMU instants: the nearest whole divisor of the
  // IMU rate to baro_rate_hz (50 Hz: an MS5611 at OSR 4096 alternating pressure and temperature).
  BaroParams baro{};
  double baro_rate_hz = 50.0;

  bool in_outage(double t_s) const { return in_window(gps_outages_s, t_s); }
};

}  // namespace insd::sim
