// Reads a plugin's validated option table, falling back to the declared defaults for keys the
// table lacks (the runtime fills them in already; code that builds a PluginConfig by hand, such as
// a test, need not). Private to the sim plugin.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <toml++/toml.h>

#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::sim {

class OptionReader {
 public:
  OptionReader(const toml::table& given, const OptionSpec* specs, std::size_t n_specs);

  bool has(std::string_view key) const { return table_.contains(key); }
  const toml::node* node(std::string_view key) const { return table_.get(key); }
  double number(std::string_view key) const;  // integer or float
  std::int64_t integer(std::string_view key) const;
  bool boolean(std::string_view key) const;
  std::string string(std::string_view key) const;
  Eigen::Vector3d vec3(std::string_view key) const;
  Eigen::Matrix3d mat3(std::string_view key) const;

 private:
  toml::table table_;
};

// A number from a node that holds an integer or a float (NaN otherwise).
double as_number(const toml::node* n);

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
