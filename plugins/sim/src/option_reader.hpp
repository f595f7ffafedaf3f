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

}  // namespace insd::sim
