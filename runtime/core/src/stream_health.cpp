#include "insd/core/stream_health.hpp"

#include <algorithm>

namespace insd::core {

std::int64_t StreamHealth::stale_after_ns() const {
  const double rate = learned_rate_hz();
  if (rate <= 0.0) return kMinStaleNs;
  return std::max(kMinStaleNs, static_cast<std::int64_t>(kStalePeriods * 1e9 / rate));
}

void StreamHealth::on_record(std::int64_t t_ns) {
  if (last_t_ns_ != kNone && t_ns - last_t_ns_ > stale_after_ns()) {
    window_start_ns_ = kNone;  // back from a stall: measure afresh
  }
  last_t_ns_ = t_ns;
  if (window_start_ns_ == kNone) {
    window_start_ns_ = t_ns;
    window_records_ = 0;
    return;
  }
  ++window_records_;
  if (window_records_ >= kWindowRecords && t_ns - window_start_ns_ >= kWindowNs) close_window();
}

void StreamHealth::close_window() {
  const double measured_hz =
      static_cast<double>(window_records_) * 1e9 / static_cast<double>(last_t_ns_ - window_start_ns_);
  window_start_ns_ = last_t_ns_;
  window_records_ = 0;
  if (learned_windows_ < kLearnWindows) {
    ++learned_windows_;
    learned_hz_ += (measured_hz - learned_hz_) / learned_windows_;  // running mean
    return;
  }
  const double ratio = measured_hz / learned_hz_;
  const bool bad = ratio < kLowRatio || ratio > kHighRatio;
  if (bad && !rate_bad_) ++rate_faults_;
  if (!bad) learned_hz_ += 0.1 * (measured_hz - learned_hz_);
  rate_bad_ = bad;
}

void StreamHealth::report(std::int64_t now_ns, std::uint64_t time_rejected_total, bool finished,
                          StreamStats& out) {
  out.age_ns = last_t_ns_ == kNone ? -1 : now_ns - last_t_ns_;
  const bool stale = !finished && (out.age_ns < 0 || out.age_ns > stale_after_ns());
  if (stale && !stale_ && last_t_ns_ != kNone) ++stalls_;
  stale_ = stale;
  const bool time_jumped = time_rejected_total > time_rejected_seen_;
  time_rejected_seen_ = time_rejected_total;
  if (stale) out.flags |= kStreamStale;
  if (!finished && (rate_bad_ || time_jumped)) out.flags |= kStreamDegraded;
  out.stalls = stalls_;
  out.rate_faults = rate_faults_;
  out.learned_rate_hz = static_cast<float>(learned_rate_hz());
}

}  // namespace insd::core
