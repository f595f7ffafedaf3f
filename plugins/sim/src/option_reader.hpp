// The sim plugin's view of its options: the shared typed view (insd/option_view.hpp: the
// validated table, defaults from the declaration alone) plus the Eigen vectors and matrices the
// simulator works in. Private to the sim plugin.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <toml++/toml.h>

#include "insd/option_view.hpp"
#include "insd/sim/robot_effects.hpp"
#include "insd/status.hpp"

namespace insd::sim {

class OptionReader : public Options {
 public:
  using Options::Options;
  Eigen::Vector3d vec3(std::string_view key) const;  // a kFloatArray of 3 (NaN where short)
  Eigen::Matrix3d mat3(std::string_view key) const;  // a 3 x 3 kMatrix (NaN where short)
};

// A number from a node that holds an integer or a float (NaN otherwise).
double as_number(const toml::node* n);

// Reads the windows [[start_s, end_s], ...] of option `key` (empty when absent); robot_effects.cpp.
Status parse_windows(const toml::node* node, const char* key, TimeWindows& out);

// The `rotor_hz_hover` and `vibration_*` / `motor_field_uT` keys (both vehicles); robot_effects.cpp.
RotorEffectParams read_rotor_effects(const OptionReader& o);
// The robot's vibration, GNSS outages and magnet passes (robot_effects.hpp); robot_effects.cpp.
Status configure_robot_effects(const OptionReader& o, RobotEffectSettings& out);

// Calls parse(table, where) for each table of the array option `name` (where = "name[i]: ", for
// messages); stops at the first error.
template <typename Parse>
Status for_each_table(const toml::node* node, const std::string& name, Parse&& parse) {
  const toml::array* tables = node != nullptr ? node->as_array() : nullptr;
  if (tables == nullptr) return Status::error(name + ": expected an array of segment tables");
  for (std::size_t i = 0; i < tables->size(); ++i) {
    const std::string where = name + "[" + std::to_string(i) + "]: ";
    const toml::table* t = tables->get(i)->as_table();
    if (t == nullptr) return Status::error(where + "expected a table");
    if (Status st = parse(*t, where); !st) return st;
  }
  return Status::ok();
}

}  // namespace insd::sim
