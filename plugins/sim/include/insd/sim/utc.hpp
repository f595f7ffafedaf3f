// UTC date-time text for the simulator's configurable start time.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace insd::sim {

// "YYYY-MM-DDTHH:MM:SS[.fff]Z" (Z optional) -> ns since the Unix epoch; nullopt when malformed.
std::optional<std::int64_t> parse_utc_ns(std::string_view text);

// The true UTC of the instant t_sim_ns (simulated ns since the start, which every record's t_ns
// is offset from) of a run that started at start_utc_ns: what a perfect receiver would say.
inline std::int64_t true_utc_ns(std::int64_t start_utc_ns, std::int64_t t_sim_ns) {
  return start_utc_ns + t_sim_ns;
}

}  // namespace insd::sim
