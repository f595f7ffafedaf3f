// The one clock of the runtime's threads: CLOCK_MONOTONIC in nanoseconds (vDSO: no system call,
// real-time safe), and a plain sleep on it for the non-real-time loops.
#pragma once

#include <time.h>

#include <cstdint>

namespace insd::core {

inline std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline void sleep_for_ns(std::int64_t ns) {
  const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  nanosleep(&ts, nullptr);
}

}  // namespace insd::core
