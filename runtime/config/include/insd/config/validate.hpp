// Validation of a TOML table against a declared OptionSpec table (insd/options.hpp).
//
// One mechanism for everything: plugins' tables and the runtime's own sections ([runtime], the
// generic keys of [[source]], [estimator], ...) are all declared as OptionSpec tables and checked
// here, so `insd --describe` and the error messages always agree with what is accepted.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "insd/config/issue.hpp"
#include "insd/options.hpp"

namespace insd::config {

// Validates `table` (which must come from the parser, so its nodes carry source positions) and
// returns a copy with the defaults filled in and integers widened to floats where the option is
// a float (also inside float arrays, matrices and pair arrays); nested kTable / kTableArray are
// validated recursively. Problems are appended to `issues`, each naming `file`, the line, `where`
// and the key. Keys in `ignore_keys` are neither checked nor copied (the runtime's generic keys
// inside a plugin's table) but count as valid keys in "did you mean" suggestions.
toml::table validate(const toml::table& table, insd::OptionTable specs, std::string_view file,
                     std::string_view where, std::vector<Issue>& issues,
                     std::span<const std::string_view> ignore_keys = {});

// The same, but keys not in `specs` are skipped silently instead of reported: for tables whose
// remaining keys belong to someone else (a plugin's options beside the generic keys).
toml::table validate_known(const toml::table& table, insd::OptionTable specs,
                           std::string_view file, std::string_view where,
                           std::vector<Issue>& issues);

// "[source.0]" + "calibration" -> "[source.0.calibration]"; "" + "x" -> "[x]".
std::string nested_where(std::string_view where, std::string_view key);

// "float", "integer array", "enum", ... as --describe and the messages say it.
std::string_view type_name(insd::OptionType type);

}  // namespace insd::config
