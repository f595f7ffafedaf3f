// Declared options: every plugin exports a table of the config keys it accepts.
//
// One declaration serves three purposes, so documentation cannot drift from behaviour (the
// GStreamer gst-inspect idea): the runtime validates each config table against it before anything
// starts, fills in the defaults, and `insd --describe NAME` prints it.
//
// A plugin declares its table as a constexpr array, e.g.
//
//   constexpr insd::OptionSpec kOptions[] = {
//     {.key = "rate_hz", .type = insd::OptionType::kFloat, .default_toml = "100.0",
//      .meaning = "IMU output rate", .min = 1.0, .max = 2000.0},
//     {.key = "speed", .type = insd::OptionType::kNumberOrKeyword, .default_toml = "\"max\"",
//      .meaning = "replay speed: factor of real time, or \"max\"", .min = 0.01, .max = 100.0,
//      .choices = "max"},
//   };
#pragma once

#include <array>
#include <cstddef>
#include <limits>

namespace insd {

enum class OptionType : unsigned char {
  kBool,
  kInteger,
  kFloat,            // accepts integers too (100 is a valid float option)
  kString,
  kEnum,             // a string from `choices` ("a|b|c")
  kFloatArray,       // [1.0, 2.0, ...]; `length` fixes its size when non-zero; min/max per element
  kIntegerArray,
  kStringArray,
  kPairArray,        // [[a, b], [c, d], ...] of floats (e.g. time windows)
  kMatrix,           // `length` x `length` array of float arrays
  kTable,            // nested table, validated against `children`
  kTableArray,       // array of tables ([[x]] or [{...}, ...]), each validated against `children`
  kNumberOrKeyword,  // a float in [min, max] or one of `choices` (e.g. speed = 1.0 or "max")
};

inline constexpr double kNoMin = -std::numeric_limits<double>::infinity();
inline constexpr double kNoMax = std::numeric_limits<double>::infinity();

struct OptionSpec {
  const char* key = nullptr;
  OptionType type = OptionType::kFloat;
  // Default as a TOML value literal ("100", "\"max\"", "[0.0, 0.0, 0.0]"); nullptr means the key
  // is required; "" means optional with no default (absent stays absent).
  const char* default_toml = "";
  const char* meaning = "";  // one line, shown by --describe and in error messages
  double min = kNoMin;       // numeric range (inclusive), per element for arrays
  double max = kNoMax;
  const char* choices = nullptr;  // kEnum / kNumberOrKeyword: "a|b|c"
  int length = 0;                 // fixed array length / matrix size; 0 = any
  const OptionSpec* children = nullptr;  // kTable / kTableArray
  std::size_t n_children = 0;
};

// A view of a declared table, as the runtime receives it from a plugin descriptor.
struct OptionTable {
  const OptionSpec* specs = nullptr;
  std::size_t size = 0;
};

template <std::size_t N>
constexpr OptionTable options_of(const OptionSpec (&specs)[N]) {
  return OptionTable{specs, N};
}
template <std::size_t N>
constexpr OptionTable options_of(const std::array<OptionSpec, N>& specs) {
  return OptionTable{specs.data(), N};
}

// One table from a shared fragment and a plugin's own options (e.g. the attitude estimators'
// common keys, plugins/common): `inline constexpr auto kOptions = join_options(kShared, kOwn);`.
template <std::size_t N, std::size_t M>
constexpr std::array<OptionSpec, N + M> join_options(const OptionSpec (&a)[N], const OptionSpec (&b)[M]) {
  std::array<OptionSpec, N + M> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < M; ++i) out[N + i] = b[i];
  return out;
}

}  // namespace insd
