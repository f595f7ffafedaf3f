#include "insd/core/channels.hpp"

#include <time.h>

namespace insd::core {

void lockstep_backoff() {
  const timespec ts{0, 20'000};
  nanosleep(&ts, nullptr);
}

std::int64_t SourceChannel::now_ns() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

bool SourceChannel::push(const SensorRecord& record) {
  if (lockstep_) {
    while (!ring.has_space()) {
      if (stop_requested()) return false;
      lockstep_backoff();
    }
  }
  const bool ok = ring.try_push(record);
  // Published after the record itself (release): a consumer that sees the watermark sees the record.
  watermark.store(record.t_ns(), std::memory_order_release);
  return ok;
}

}  // namespace insd::core
