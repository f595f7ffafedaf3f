// Names in records: fixed-size char arrays (records are trivially copyable and cross the rings
// by value), such as NavState::estimator and StreamStats::name. One set of rules for writing
// and reading them, so no copy can overrun or leak stale bytes:
//   - written: cut to N - 1 characters, NUL-terminated, the rest zero-filled (the bytes of a
//     record or a state file do not depend on what the buffer held before);
//   - read: a writer that filled all N bytes left no terminator, so read at most N.
// Allocation-free: usable on the real-time thread.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string_view>

namespace insd {

// The name held in a record's char[N] (terminated or not).
template <std::size_t N>
std::string_view name_view(const char (&name)[N]) {
  return {name, strnlen(name, N)};
}

// From any text (a std::string, a terminated C string: not nullptr).
template <std::size_t N>
void copy_name(char (&dst)[N], std::string_view src) {
  static_assert(N > 0);
  const std::size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst, src.data(), n);
  std::memset(dst + n, 0, N - n);
}

// From a record's char[From] into a buffer with room for its terminator (a bounded IDL string is
// char[From + 1], a printf argument wants one).
template <std::size_t To, std::size_t From>
  requires(To > From)
void copy_name(char (&dst)[To], const char (&src)[From]) {
  copy_name(dst, name_view(src));
}

}  // namespace insd
