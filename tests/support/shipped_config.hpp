// A board config shipped in config/, as the tests of its source plugin check it: its source's keys
// are all declared, and it flies the ekf with the complementary filter as the fallback.
#pragma once

#include <cstdlib>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/plugin.hpp"

namespace insd::test {

// Keys every [[source]] takes, handled by the runtime (docs/design.md, README "Configuration").
inline const std::set<std::string> kGenericSourceKeys = {"plugin",        "name",     "mounting", "calibration",
                                                         "ring_capacity", "priority", "cpu",      "required"};

// config/`file` of the source tree (INSD_SOURCE_DIR, which ctest sets).
inline toml::table shipped_config(const std::string& file) {
  const char* src = std::getenv("INSD_SOURCE_DIR");
  EXPECT_NE(src, nullptr) << "run through ctest (INSD_SOURCE_DIR)";
  return toml::parse_file(std::string(src != nullptr ? src : ".") + "/config/" + file);
}

// The last [[source]] of `config` whose plugin is `plugin` (nullptr when there is none).
inline const toml::table* source_of(const toml::table& config, const std::string& plugin) {
  const toml::table* source = nullptr;
  if (const toml::array* sources = config["source"].as_array(); sources != nullptr) {
    for (const auto& s : *sources)
      if (s.as_table() && (*s.as_table())["plugin"].value_or(std::string()) == plugin) source = s.as_table();
  }
  return source;
}

// Every key of `source` is one of `options` (the plugin's declaration) or a generic source key.
template <std::size_t N>
void expect_declared_keys(const toml::table& source, const OptionSpec (&options)[N]) {
  std::set<std::string> declared = kGenericSourceKeys;
  for (const OptionSpec& o : options) declared.insert(o.key);
  for (const auto& [key, value] : source) EXPECT_TRUE(declared.count(std::string(key.str()))) << "undeclared key " << key.str();
}

inline void expect_ekf_with_complementary_fallback(const toml::table& config) {
  EXPECT_EQ(config["estimator"]["primary"].value_or(std::string()), "ekf");
  EXPECT_EQ(config["estimator"]["fallback"].value_or(std::string()), "complementary");
}

}  // namespace insd::test
