// Short renderings of numbers, TOML values and option ranges for messages and --describe.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "insd/options.hpp"

namespace insd::config::detail {

std::string number_text(double v);                 // 2000, 0.05, 1e-06
std::string node_text(const toml::node& node);     // as written in TOML, shortened if long
std::string_view node_type_name(const toml::node& node);  // "string", "integer", "float", ...
std::vector<std::string> split_choices(const char* choices);  // "a|b" -> {"a", "b"}
std::string quoted_list(const std::vector<std::string>& items);  // "a", "b", "c"
bool has_range(const insd::OptionSpec& spec);
std::string range_text(const insd::OptionSpec& spec);  // "[1, 2000]", ">= 0", "<= 5", ""

}  // namespace insd::config::detail
