// The one clock of insd: CLOCK_MONOTONIC in nanoseconds, as every record's t_ns is stamped
// (records.hpp), and the few conversions and sleeps on it. Reads go through the vDSO (no system
// call), so they are real-time safe; the sleeps are for source and sink threads, never the
// estimator's cycle. Header-only, for libraries, plugins and tools alike.
#pragma once

#include <time.h>

#include <cerrno>
#include <cstdint>

namespace insd {

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;

inline std::int64_t ns_from_timespec(const timespec& ts) {
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

inline timespec timespec_from_ns(std::int64_t ns) {
  return timespec{.tv_sec = static_cast<time_t>(ns / kNsPerSecond), .tv_nsec = static_cast<long>(ns % kNsPerSecond)};
}

// Any POSIX clock in nanoseconds (CLOCK_REALTIME for UTC; CLOCK_MONOTONIC: monotonic_ns()).
inline std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return ns_from_timespec(ts);
}

inline std::int64_t monotonic_ns() { return clock_ns(CLOCK_MONOTONIC); }
inline std::int64_t realtime_ns() { return clock_ns(CLOCK_REALTIME); }

// Sleeps until CLOCK_MONOTONIC reaches deadline_ns (an absolute time, so the wake-ups of a loop
// do not drift); a signal's EINTR sleeps again.
inline void sleep_until_monotonic_ns(std::int64_t deadline_ns) {
  const timespec ts = timespec_from_ns(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Sleeps for ns (relative; <= 0 returns at once).
inline void sleep_for_ns(std::int64_t ns) {
  if (ns <= 0) return;
  const timespec ts = timespec_from_ns(ns);
  clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
}

}  // namespace insd
