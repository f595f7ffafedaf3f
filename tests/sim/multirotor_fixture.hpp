// Test fixture for the multirotor: the sim source configured from config/sim-uav.toml's [[source]]
// table (so the shipped config is what the tests fly), with overrides in TOML.
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/plugin.hpp"
#include "insd/sim/sim_source.hpp"
#include "sim_fixture.hpp"

namespace insd::sim::testing {

// The options of config/sim-uav.toml's sim source, at speed "max", with `overrides` (TOML lines,
// multi-line arrays too) replacing keys.
inline toml::table uav_options(const std::string& overrides) {
  toml::table config = toml::parse_file(INSD_SIM_UAV_CONFIG);
  toml::table options = *config["source"][0].as_table();
  for (const char* key : {"plugin", "name", "ring_capacity"}) options.erase(key);
  options.insert_or_assign("speed", "max");
  // One key at a time (a later one replaces an earlier one, as in parse_options()); a value that
  // spans lines (a flight plan) is read once its lines parse.
  std::string chunk;
  std::size_t pos = 0;
  while (pos < overrides.size()) {
    std::size_t end = overrides.find('\n', pos);
    if (end == std::string::npos) end = overrides.size();
    chunk += overrides.substr(pos, end - pos) + "\n";
    pos = end + 1;
    try {
      for (auto&& [key, value] : toml::parse(chunk)) options.insert_or_assign(key, value);
      chunk.clear();
    } catch (const toml::parse_error&) {
      // not complete yet
    }
  }
  EXPECT_TRUE(chunk.find_first_not_of(" \t\n") == std::string::npos) << "unparsed overrides: " << chunk;
  return options;
}

inline Status configure_uav(SimSource& sim, const std::string& overrides) {
  return configure_table(sim, uav_options(overrides));
}

inline std::vector<SensorRecord> run_uav(const std::string& overrides) { return run_table(uav_options(overrides)); }

// Everything random or rotor-made off: the rigid-body readings alone.
inline constexpr const char* kUavClean =
    "ideal_sensors = true\n"
    "vibration_accel_rms_m_s2 = [0.0, 0.0, 0.0]\nvibration_gyro_rms_deg_s = [0.0, 0.0, 0.0]\n"
    "vibration_accel_noise_m_s2 = 0.0\nvibration_gyro_noise_deg_s = 0.0\n"
    "motor_field_uT = [0.0, 0.0, 0.0]\n";

}  // namespace insd::sim::testing
