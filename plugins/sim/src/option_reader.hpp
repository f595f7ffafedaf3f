// The sim plugin's view of its options: the shared typed view (insd/option_view.hpp: the
// validated table, defaults from the declaration alone) plus the Eigen vectors and matrices the
// simulator works in. Private to the sim plugin.
#pragma once

#include <cstddef>
#include <vector>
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

// A segment kind as the "kind" key names it.
template <typename Kind>
struct KindName {
  const char* name;
  Kind kind;
};

// Reads the array option `name` of segment tables into `out` (cleared first): each table needs a
// "kind" among `kinds` and a positive "duration_s"; read_rest(table, where, segment) then reads
// the keys of its kind into the segment, whose kind and duration_s are set.
template <typename Segment, typename Kind, std::size_t N, typename ReadRest>
Status parse_segments(const toml::node* node, const std::string& name, const KindName<Kind> (&kinds)[N],
                      std::vector<Segment>& out, ReadRest&& read_rest) {
  out.clear();
  return for_each_table(node, name, [&](const toml::table& t, const std::string& where) {
    const std::string kind = t["kind"].value_or(std::string{});
    Segment s;
    bool known = false;
    std::string choices;
    for (std::size_t i = 0; i < N; ++i) {
      if (kind == kinds[i].name) {
        s.kind = kinds[i].kind;
        known = true;
      }
      choices += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(kinds[i].name);
    }
    if (!known) return Status::error(where + "kind must be " + choices + ", not \"" + kind + "\"");
    s.duration_s = as_number(t.get("duration_s"));
    if (!(s.duration_s > 0.0)) return Status::error(where + "needs a positive duration_s");
    if (Status st = read_rest(t, where, s); !st) return st;
    out.push_back(s);
    return Status::ok();
  });
}

}  // namespace insd::sim
