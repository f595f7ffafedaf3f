// Deadline monitor of the periodic estimator cycle.
//
// Per cycle it records the wake-up latency (actual minus scheduled wake-up) and the execution
// time, counts a miss when the cycle ends after its deadline (scheduled + period), keeps log2
// histograms, min/mean/max and the longest run of consecutive misses. After an overrun the next
// wake-up is the next period *on the original grid* that is still in the future, and the periods
// jumped over are counted as skipped: the loop never bursts to catch up, which would hand the
// estimator several cycles' worth of stale work back to back.
//
// Used only by the estimator thread: no atomics, no allocation.
#pragma once

#include <cstdint>

#include "insd/records.hpp"

namespace insd::core {

class DeadlineMonitor {
 public:
  explicit DeadlineMonitor(std::int64_t period_ns);

  // One finished cycle: when it was due to wake, when it woke, when it ended.
  void record(std::int64_t scheduled_ns, std::int64_t woke_ns, std::int64_t end_ns);
  // The next wake-up after a cycle scheduled at `scheduled_ns` that ended at `now_ns`.
  std::int64_t next_wakeup(std::int64_t scheduled_ns, std::int64_t now_ns);

  const DeadlineStats& stats() const { return stats_; }
  std::int64_t period_ns() const { return stats_.period_ns; }

  // Histogram bin of a duration: bin i holds [2^(i+7), 2^(i+8)) ns; below 256 ns -> bin 0.
  static int bin_of(std::int64_t ns);

 private:
  DeadlineStats stats_{};
  std::int64_t wake_sum_ns_ = 0;
  std::int64_t exec_sum_ns_ = 0;
  std::uint64_t miss_run_ = 0;
};

}  // namespace insd::core
