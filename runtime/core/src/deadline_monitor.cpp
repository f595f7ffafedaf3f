#include "insd/core/deadline_monitor.hpp"

#include <algorithm>
#include <bit>

namespace insd::core {

DeadlineMonitor::DeadlineMonitor(std::int64_t period_ns) { stats_.period_ns = period_ns; }

int DeadlineMonitor::bin_of(std::int64_t ns) {
  if (ns < 256) return 0;
  const int log2 = 63 - std::countl_zero(static_cast<std::uint64_t>(ns));
  return std::min(log2 - 7, kLatencyBins - 1);
}

void DeadlineMonitor::record(std::int64_t scheduled_ns, std::int64_t woke_ns, std::int64_t end_ns) {
  const std::int64_t wake = std::max<std::int64_t>(0, woke_ns - scheduled_ns);
  const std::int64_t exec = std::max<std::int64_t>(0, end_ns - woke_ns);
  DeadlineStats& s = stats_;
  if (s.cycles == 0) {
    s.wake_min_ns = s.wake_max_ns = wake;
    s.exec_min_ns = s.exec_max_ns = exec;
  }
  ++s.cycles;
  s.wake_min_ns = std::min(s.wake_min_ns, wake);
  s.wake_max_ns = std::max(s.wake_max_ns, wake);
  s.exec_min_ns = std::min(s.exec_min_ns, exec);
  s.exec_max_ns = std::max(s.exec_max_ns, exec);
  wake_sum_ns_ += wake;
  exec_sum_ns_ += exec;
  s.wake_mean_ns = wake_sum_ns_ / static_cast<std::int64_t>(s.cycles);
  s.exec_mean_ns = exec_sum_ns_ / static_cast<std::int64_t>(s.cycles);
  ++s.wake_hist[bin_of(wake)];
  ++s.exec_hist[bin_of(exec)];

  if (end_ns > scheduled_ns + s.period_ns) {
    ++s.misses;
    ++miss_run_;
    s.longest_miss_run = std::max(s.longest_miss_run, miss_run_);
  } else {
    miss_run_ = 0;
  }
}

std::int64_t DeadlineMonitor::next_wakeup(std::int64_t scheduled_ns, std::int64_t now_ns) {
  const std::int64_t period = stats_.period_ns;
  std::int64_t next = scheduled_ns + period;
  if (next <= now_ns) {
    // Overrun: jump to the first grid point still ahead of us; the ones in between are skipped.
    const std::int64_t behind = (now_ns - next) / period + 1;
    next += behind * period;
    stats_.skipped_periods += static_cast<std::uint64_t>(behind);
  }
  return next;
}

}  // namespace insd::core
