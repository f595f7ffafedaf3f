// Why a sentence (or a run of bytes) was not used, and the counters that say how often.
//
// Bad input is never an error that stops anything: it is counted by reason and dropped, so a
// person looking at the diagnostics sees *why* a receiver's data is not getting through.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace insd::nmea {

enum class Reject : std::uint8_t {
  kNone = 0,          // accepted
  kTooLong,           // longer than the configured limit
  kGarbage,           // does not start with '$' / '!' or its address field is not an NMEA address
  kBadCharacter,      // a byte outside printable ASCII, or CR/LF inside the sentence
  kChecksumMissing,   // no "*hh" while checksums are required
  kChecksumMismatch,  // "*hh" present but wrong (or not two hex digits)
  kSyntax,            // a field does not parse, is out of range, or fields are missing
  kUnsupported,       // valid framing, but a talker or sentence type insd does not use
  kCount
};

inline constexpr std::size_t kRejectReasons = static_cast<std::size_t>(Reject::kCount);

// Short stable name ("checksum_mismatch"), used in JSON summaries and logs.
const char* to_string(Reject reason);

struct Counters {
  std::uint64_t accepted = 0;  // sentences parsed and used
  std::array<std::uint64_t, kRejectReasons> rejected{};  // by Reject; [kNone] stays 0
  // Valid sentences that arrived after their epoch had been closed (dropped, not malformed).
  std::uint64_t late = 0;

  std::uint64_t operator[](Reject r) const { return rejected[static_cast<std::size_t>(r)]; }
  void count(Reject r) {
    if (r == Reject::kNone) {
      ++accepted;
    } else {
      ++rejected[static_cast<std::size_t>(r)];
    }
  }
  // Everything rejected; `malformed()` leaves out kUnsupported, which is valid data we ignore.
  std::uint64_t total_rejected() const;
  std::uint64_t malformed() const { return total_rejected() - (*this)[Reject::kUnsupported]; }
};

}  // namespace insd::nmea
