#include "insd/nmea/reject.hpp"

namespace insd::nmea {

const char* to_string(Reject reason) {
  switch (reason) {
    case Reject::kNone: return "accepted";
    case Reject::kTooLong: return "too_long";
    case Reject::kGarbage: return "garbage";
    case Reject::kBadCharacter: return "bad_character";
    case Reject::kChecksumMissing: return "checksum_missing";
    case Reject::kChecksumMismatch: return "checksum_mismatch";
    case Reject::kSyntax: return "syntax";
    case Reject::kUnsupported: return "unsupported";
    case Reject::kCount: break;
  }
  return "unknown";
}

std::uint64_t Counters::total_rejected() const {
  std::uint64_t n = 0;
  for (auto v : rejected) n += v;
  return n;
}

}  // namespace insd::nmea
