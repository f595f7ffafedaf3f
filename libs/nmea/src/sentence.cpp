#include "insd/nmea/sentence.hpp"

namespace insd::nmea {
namespace {

bool is_line_end(char c) { return c == '\r' || c == '\n'; }
bool is_space(char c) { return c == ' ' || c == '\t' || is_line_end(c); }
bool is_printable(char c) { return c >= 0x20 && c <= 0x7e; }
bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

Reject classify_address(std::string_view a, Sentence& out) {
  for (char c : a) {
    if (!is_upper(c) && !is_digit(c)) return Reject::kSyntax;
  }
  if (a.size() >= 4 && a[0] == 'P') {
    out.kind = AddressKind::kProprietary;
    out.talker = {};
    out.type = a.substr(1, 3);
    return Reject::kNone;
  }
  if (a.size() != 5) return Reject::kSyntax;
  for (char c : a.substr(0, 2)) {
    if (!is_upper(c)) return Reject::kSyntax;
  }
  if (a[4] == 'Q' && is_upper(a[2]) && is_upper(a[3])) {
    out.kind = AddressKind::kQuery;
    out.talker = a.substr(0, 2);
    out.type = a.substr(2, 2);
    return Reject::kNone;
  }
  for (char c : a.substr(2)) {
    if (!is_upper(c)) return Reject::kSyntax;
  }
  out.kind = AddressKind::kStandard;
  out.talker = a.substr(0, 2);
  out.type = a.substr(2, 3);
  return Reject::kNone;
}

}  // namespace

std::uint8_t checksum(std::string_view text) {
  std::size_t i = (!text.empty() && text[0] == '$') ? 1 : 0;
  std::uint8_t x = 0;
  for (; i < text.size() && text[i] != '*'; ++i) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(text[i]));
  return x;
}

Reject split_sentence(std::string_view s, const CheckOptions& options, Sentence& out) {
  if (options.lenient_text) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  } else {
    while (!s.empty() && is_line_end(s.back())) s.remove_suffix(1);
  }
  if (s.empty()) return Reject::kGarbage;
  if (options.max_len != 0 && s.size() > options.max_len) return Reject::kTooLong;

  out.start = s[0];
  if (s[0] == '$' || s[0] == '!') {
    s.remove_prefix(1);
  } else if (options.lenient_text) {
    out.start = '\0';
  } else {
    return Reject::kGarbage;
  }
  for (char c : s) {
    if (!is_printable(c)) return Reject::kBadCharacter;
  }

  // Checksum: the first '*' ends the data; exactly two hex digits must follow it.
  std::size_t star = s.find('*');
  out.has_checksum = star != std::string_view::npos;
  if (out.has_checksum) {
    if (s.size() - star != 3) return Reject::kChecksumMismatch;
    int hi = hex_value(s[star + 1]);
    int lo = hex_value(s[star + 2]);
    if (hi < 0 || lo < 0) return Reject::kChecksumMismatch;
    std::uint8_t x = 0;
    for (std::size_t i = 0; i < star; ++i) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(s[i]));
    if (x != static_cast<std::uint8_t>(hi * 16 + lo)) return Reject::kChecksumMismatch;
    s = s.substr(0, star);
  } else if (options.require_checksum) {
    return Reject::kChecksumMissing;
  }

  std::size_t comma = s.find(',');
  out.address = s.substr(0, comma);
  if (Reject r = classify_address(out.address, out); r != Reject::kNone) return r;

  out.n_fields = 0;
  out.fields_truncated = false;
  if (comma == std::string_view::npos) return Reject::kNone;
  std::string_view rest = s.substr(comma + 1);
  while (true) {
    std::size_t next = rest.find(',');
    if (out.n_fields == kMaxFields) {
      out.fields_truncated = true;
      break;
    }
    out.fields[out.n_fields++] = rest.substr(0, next);
    if (next == std::string_view::npos) break;
    rest.remove_prefix(next + 1);
  }
  return Reject::kNone;
}

}  // namespace insd::nmea
