// Health of one source stream as the estimator stage sees it: stale when nothing arrived for a
// while, degraded when its rate leaves the band around the rate it has shown so far, or when
// the runtime refused some of its timestamps since the last report. Both flags clear by
// themselves when the stream behaves again, and every episode is counted.
//
// The rate is measured on the records' own timestamps, not on when the estimator happened to
// drain them, so it means the same in real time on a loaded machine and in lockstep replay:
// records per second of data, over windows of at least kWindowNs and kWindowRecords records
// (a 1 Hz GNSS is measured over ~8 s, a 200 Hz IMU over 1 s). The first kLearnWindows windows
// learn the rate; after that a window below 2/3 or above 3/2 of it is a rate fault (so half
// or double rate is caught, jitter is not), and windows inside the band let the learned rate
// follow slow drift. A gap longer than the stale limit restarts the window, so one stall is
// counted as a stall, not also as a rate fault.
//
// Estimator thread only: plain members, no allocation.
#pragma once

#include <cstdint>
#include <limits>

#include "insd/records.hpp"

namespace insd::core {

class StreamHealth {
 public:
  static constexpr std::int64_t kWindowNs = 1'000'000'000;
  static constexpr std::uint64_t kWindowRecords = 8;
  static constexpr int kLearnWindows = 3;
  static constexpr double kLowRatio = 2.0 / 3.0;
  static constexpr double kHighRatio = 3.0 / 2.0;
  static constexpr std::int64_t kMinStaleNs = 1'000'000'000;
  static constexpr double kStalePeriods = 4.0;  // stale after 4 expected intervals (at least 1 s)

  // A record of the stream reached the estimator stage.
  void on_record(std::int64_t t_ns);
  // At each Diagnostics: age, learned rate, the stale/degraded flags and their episode counts.
  // `time_rejected_total` is the stream's running count of refused timestamps.
  void report(std::int64_t now_ns, std::uint64_t time_rejected_total, bool finished, StreamStats& out);

  std::int64_t stale_after_ns() const;
  double learned_rate_hz() const { return learned_windows_ >= kLearnWindows ? learned_hz_ : 0.0; }

 private:
  static constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min();
  void close_window();

  std::int64_t last_t_ns_ = kNone;
  std::int64_t window_start_ns_ = kNone;
  std::uint64_t window_records_ = 0;
  double learned_hz_ = 0.0;
  int learned_windows_ = 0;
  bool rate_bad_ = false;
  bool stale_ = false;
  std::uint64_t time_rejected_seen_ = 0;
  std::uint32_t stalls_ = 0;
  std::uint32_t rate_faults_ = 0;
};

}  // namespace insd::core
