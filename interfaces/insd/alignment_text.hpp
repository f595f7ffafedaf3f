// Names of NavState::alignment (AlignmentKind) and its AlignmentWait bits, for the console's
// line and the service's log (one spelling everywhere a person reads them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "insd/records.hpp"

namespace insd {

constexpr std::string_view alignment_name(std::uint8_t kind) {
  switch (static_cast<AlignmentKind>(kind)) {
    case AlignmentKind::kNone: return "none";
    case AlignmentKind::kStatic: return "static";
    case AlignmentKind::kGravityAveraged: return "gravity_averaged";
    case AlignmentKind::kGnssVelocity: return "gnss_velocity";
    case AlignmentKind::kGnssCourse: return "gnss_course";
    case AlignmentKind::kHandover: return "handover";
    case AlignmentKind::kAttitudeOnly: return "attitude_only";
  }
  return "unknown";
}

// The wait bits as "gnss+heading" (empty when none): returns the length written into out
// (cut to out_len - 1, always terminated).
inline std::size_t alignment_wait_text(std::uint8_t wait, char* out, std::size_t out_len) {
  constexpr struct {
    std::uint8_t bit;
    std::string_view name;
  } kBits[] = {{kAlignWaitGnss, "gnss"},
               {kAlignWaitHeading, "heading"},
               {kAlignWaitGravity, "gravity"},
               {kAlignWaitSpeed, "speed"}};
  std::size_t n = 0;
  if (out_len == 0) return 0;
  for (const auto& b : kBits) {
    if ((wait & b.bit) == 0) continue;
    if (n > 0 && n + 1 < out_len) out[n++] = '+';
    for (const char c : b.name) {
      if (n + 1 >= out_len) break;
      out[n++] = c;
    }
  }
  out[n] = '\0';
  return n;
}

}  // namespace insd
