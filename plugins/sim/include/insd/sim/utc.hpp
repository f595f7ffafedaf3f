// UTC date-time text for the simulator's configurable start time.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace insd::sim {

// "YYYY-MM-DDTHH:MM:SS[.fff]Z" (Z optional) -> ns since the Unix epoch; nullopt when malformed.
std::optional<std::int64_t> parse_utc_ns(std::string_view text);

}  // namespace insd::sim
