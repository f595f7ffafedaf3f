// An option table with every OptionType the validator knows, nested tables and arrays of tables
// included, for the config fuzz target and the estimator stand-ins it loads (the real estimators'
// tables live in their .cpp files, out of reach without building the plugins themselves).
#pragma once

#include <iterator>

#include "insd/options.hpp"

namespace insd::fuzz {

using insd::OptionSpec;
using insd::OptionType;

inline constexpr OptionSpec kLeafOptions[] = {
    {.key = "gain", .type = OptionType::kFloat, .default_toml = "0.5", .meaning = "bounded float",
     .min = 0.0, .max = 1.0},
    {.key = "count", .type = OptionType::kInteger, .default_toml = nullptr,
     .meaning = "required integer", .min = -5, .max = 5},
    {.key = "label", .type = OptionType::kString, .default_toml = "", .meaning = "optional string"},
};

inline constexpr OptionSpec kEveryOption[] = {
    {.key = "flag", .type = OptionType::kBool, .default_toml = "false", .meaning = "bool"},
    {.key = "level", .type = OptionType::kInteger, .default_toml = "3", .meaning = "integer",
     .min = 0, .max = 99},
    {.key = "any_integer", .type = OptionType::kInteger, .default_toml = "", .meaning = "unbounded"},
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "100.0", .meaning = "float",
     .min = 1.0, .max = 2000.0},
    {.key = "any_float", .type = OptionType::kFloat, .default_toml = "", .meaning = "unbounded"},
    {.key = "path", .type = OptionType::kString, .default_toml = "\"x\"", .meaning = "string"},
    {.key = "mode", .type = OptionType::kEnum, .default_toml = "\"auto\"", .meaning = "enum",
     .choices = "auto|realtime|lockstep"},
    {.key = "offset", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "float[3]", .min = -10.0, .max = 10.0, .length = 3},
    {.key = "any_floats", .type = OptionType::kFloatArray, .default_toml = "[]",
     .meaning = "float[]"},
    {.key = "ids", .type = OptionType::kIntegerArray, .default_toml = "[]", .meaning = "integer[]"},
    {.key = "small_ids", .type = OptionType::kIntegerArray, .default_toml = "", .meaning = "int[2]",
     .min = 0, .max = 127, .length = 2},
    {.key = "names", .type = OptionType::kStringArray, .default_toml = "[]", .meaning = "string[]"},
    {.key = "windows", .type = OptionType::kPairArray, .default_toml = "[]", .meaning = "pairs",
     .min = 0.0, .max = 1e6},
    {.key = "matrix", .type = OptionType::kMatrix,
     .default_toml = "[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]", .meaning = "3 x 3",
     .min = -100.0, .max = 100.0, .length = 3},
    {.key = "square", .type = OptionType::kMatrix, .default_toml = "", .meaning = "any square"},
    {.key = "speed", .type = OptionType::kNumberOrKeyword, .default_toml = "\"max\"",
     .meaning = "number or keyword", .min = 0.01, .max = 100.0, .choices = "max"},
    {.key = "inner", .type = OptionType::kTable, .default_toml = "{}", .meaning = "table",
     .children = kLeafOptions, .n_children = std::size(kLeafOptions)},
    {.key = "items", .type = OptionType::kTableArray, .default_toml = "", .meaning = "tables",
     .children = kLeafOptions, .n_children = std::size(kLeafOptions)},
    {.key = "pair_of_items", .type = OptionType::kTableArray, .default_toml = "",
     .meaning = "exactly two tables", .length = 2, .children = kLeafOptions,
     .n_children = std::size(kLeafOptions)},
};

}  // namespace insd::fuzz
