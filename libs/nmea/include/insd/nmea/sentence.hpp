// One NMEA-0183 sentence: framing, checksum and fields, before any meaning is given to them.
//
// A sentence is `$` (or `!` for encapsulated data such as AIS), an address field, comma-separated
// data fields and an optional `*hh` checksum: the XOR of every byte between the start character and
// the `*`. Trailing CR/LF in any combination is tolerated (receivers and log files disagree); any
// other control or non-ASCII byte rejects the sentence. Nothing here allocates: the fields are views
// into the caller's text, valid as long as that text is.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "insd/nmea/reject.hpp"

namespace insd::nmea {

// XOR of the bytes after an optional leading '$' up to the first '*' or the end (the checksum the
// sentence should carry).
std::uint8_t checksum(std::string_view text);

enum class AddressKind : std::uint8_t {
  kStandard,     // "GPGGA": two-letter talker + three-letter sentence type
  kProprietary,  // "PMTK001", "PUBX", "PLCJE81B8": 'P' + three-letter manufacturer + anything
  kQuery,        // "CCGPQ": talker CC asks listener GP; the first data field names the sentence
};

// Standard sentences carry at most ~21 fields (GSV with 4 satellites and a signal id); 40 leaves
// room for proprietary ones. Fields past this are not split (`fields_truncated`).
inline constexpr std::size_t kMaxFields = 40;

struct Sentence {
  char start = '$';                // '$', '!' or '\0' (lenient text without a start character)
  AddressKind kind = AddressKind::kStandard;
  std::string_view address;        // "GPGGA"
  std::string_view talker;         // "GP" (standard and query), empty for proprietary
  std::string_view type;           // "GGA" (standard), "MTK" (proprietary manufacturer), listener (query)
  std::array<std::string_view, kMaxFields> fields{};
  std::size_t n_fields = 0;
  bool fields_truncated = false;
  bool has_checksum = false;

  // A field that is absent (past the end) reads as empty, like an empty field.
  std::string_view field(std::size_t i) const { return i < n_fields ? fields[i] : std::string_view{}; }
};

struct CheckOptions {
  bool require_checksum = true;  // strict: "*hh" must be present (it is always verified if present)
  // Text lines from files or people: surrounding whitespace is ignored and the '$' may be missing.
  // Off for receiver streams, where '$' is the only resynchronisation point.
  bool lenient_text = false;
  std::size_t max_len = 0;  // longest accepted sentence without CR/LF; 0 = no limit
};

// Frames and splits `text`. On success returns Reject::kNone and fills `out`; otherwise `out` is
// unspecified.
Reject split_sentence(std::string_view text, const CheckOptions& options, Sentence& out);

}  // namespace insd::nmea
