// The multirotor's flight-plan segment options and default flight (included by sim_options.hpp,
// whose one table also holds the multirotor's keys, so `insd --describe sim` lists them all).
#pragma once

#include <iterator>

#include "insd/options.hpp"

namespace insd::sim {

inline constexpr OptionSpec kFlightSegmentOptions[] = {
    {.key = "kind", .type = OptionType::kEnum, .default_toml = nullptr,
     .meaning = "segment kind: takeoff | hover | yaw | leg | land", .choices = "takeoff|hover|yaw|leg|land"},
    {.key = "duration_s", .type = OptionType::kFloat, .default_toml = nullptr,
     .meaning = "how long the segment lasts (s)", .min = 0.01, .max = 1e6},
    {.key = "height_m", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "takeoff: height to climb to from the ground (m); land: the height of the ground it lands on "
                "above the take-off point (m, default 0: the pad)", .min = -5000.0, .max = 5000.0},
    {.key = "yaw_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "yaw: the spin's angle in hover (deg, + = clockwise from above)", .min = -3600.0,
     .max = 3600.0},
    {.key = "forward_m_s", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "leg: velocity to ramp to along the heading (m/s, - = backwards); absent = 0",
     .min = -30.0, .max = 30.0},
    {.key = "right_m_s", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "leg: velocity to ramp to, right of the heading (m/s, - = left); absent = 0",
     .min = -30.0, .max = 30.0},
    {.key = "climb_m", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "leg: height change during the leg (m, + = up), ramped in and out", .min = -5000.0,
     .max = 5000.0},
    {.key = "yaw_rate_deg_s", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "leg: peak yaw rate of a turn while moving (deg/s, + = clockwise from above); "
                "heading changes by yaw_rate * (duration - ramp_s)",
     .min = -180.0, .max = 180.0},
};

// ~120 s: sit, take off to 10 m, hover, spin, fly forwards, sideways, backwards, climb while
// moving, come back, descend, land.
inline constexpr const char* kDefaultFlightToml =
    "[{kind = \"hover\", duration_s = 5.0},"
    " {kind = \"takeoff\", duration_s = 8.0, height_m = 10.0},"
    " {kind = \"hover\", duration_s = 5.0},"
    " {kind = \"yaw\", duration_s = 8.0, yaw_deg = 90.0},"
    " {kind = \"leg\", duration_s = 15.0, forward_m_s = 4.0},"
    " {kind = \"leg\", duration_s = 15.0, right_m_s = 4.0},"
    " {kind = \"leg\", duration_s = 15.0, forward_m_s = -4.0, climb_m = 10.0},"
    " {kind = \"leg\", duration_s = 15.0, right_m_s = -4.0, climb_m = -10.0},"
    " {kind = \"hover\", duration_s = 5.0},"
    " {kind = \"land\", duration_s = 10.0},"
    " {kind = \"hover\", duration_s = 5.0}]";

}  // namespace insd::sim
