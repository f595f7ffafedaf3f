// Human-readable documentation of plugins and option tables, like gst-inspect, generated from
// the same OptionSpec declarations the validator enforces.
#pragma once

#include <string>
#include <string_view>

#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::config {

// Name, kind, version, description, then every option: key, type, range or choices, default,
// meaning (nested tables indented).
std::string describe(const insd::PluginDescriptor& d);

// `title`, then the options as in describe().
std::string describe_options(std::string_view title, insd::OptionTable specs);

}  // namespace insd::config
