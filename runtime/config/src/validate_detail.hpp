// The validator with every knob exposed, for the service-config parser.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "insd/config/issue.hpp"
#include "insd/options.hpp"

namespace insd::config::detail {

// validate() / validate_known(), plus `position`: where to locate issues that have no node of
// their own (missing keys), for tables that were not parsed from the file (an absent sub-table
// filled with defaults). nullptr = the table's own position.
toml::table validate_impl(const toml::table& table, insd::OptionTable specs, std::string_view file,
                          std::string_view where, std::vector<Issue>& issues,
                          std::span<const std::string_view> ignore_keys, bool report_unknown,
                          const toml::source_region* position);

}  // namespace insd::config::detail
