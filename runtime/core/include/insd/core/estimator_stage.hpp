// The work of one estimator cycle, separated from the thread and the clock that drive it, so the
// real-time loop, the lockstep loop and the tests all run exactly the same code.
//
// drain(horizon): takes every record with t_ns <= horizon from the source rings, oldest first
// across sources (ties by source index: deterministic), applies each source's calibration,
// feeds the supervisor's estimators and forwards the raw record to every sink that wants it.
// publish(now): one NavState for the cycle and, once a diagnostics period, a Diagnostics record.
// The stage owns the published NavState.reset_counter (see count_resets()) and its utc_ns (one
// mapping from every GNSS fix's epoch, utc_mapping.hpp: estimators leave utc_ns alone).
//
// Real-time: no allocation, no locks, no logging; every loop is bounded (a drain takes at most
// the rings' capacity, so a producer that never stops cannot hold the cycle).
//
// Faults it reports rather than suffers: each source's stream health (stream_health.hpp:
// stale, rate, refused timestamps), a sink stuck in consume() (stale) or losing records
// (degraded), exceptions caught from the estimators (guarded_estimator.hpp), and in the final
// Diagnostics any ring whose accounting does not add up (kStreamUnbalanced). In lockstep the
// stage waits for a full sink ring, but not for ever: a sink that takes nothing for
// kLockstepSinkPatienceNs of wall time is marked stalled and its records are dropped (counted)
// until it has room again, so one blocked sink cannot freeze the estimator or the other sinks.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>

#include "insd/core/channels.hpp"
#include "insd/core/guarded_estimator.hpp"
#include "insd/core/stream_health.hpp"
#include "insd/core/supervisor.hpp"
#include "insd/core/utc_mapping.hpp"

namespace insd::core {

struct StageParams {
  std::int64_t diagnostics_period_ns = 1'000'000'000;
  bool lockstep = false;
  std::uint8_t realtime_flags = 0;  // RealtimeFlags obtained by the estimator thread
  std::uint8_t priority = 0;
};

class EstimatorStage {
 public:
  static constexpr std::int64_t kLockstepSinkPatienceNs = 2'000'000'000;
  static constexpr std::int64_t kSinkBlockedNs = 1'000'000'000;  // in one consume(): stale

  EstimatorStage(std::span<SourceChannel* const> sources, std::span<SinkChannel* const> sinks,
                 Supervisor* supervisor, const StageParams& params, const std::atomic<bool>& stop);

  std::size_t drain(std::int64_t horizon_ns);
  void publish(std::int64_t now_ns, const DeadlineStats& deadline);
  // At the end of a run: one last Diagnostics, after the final drain, so the accounting
  // (records in = consumed + dropped, for every ring) can be checked on it.
  void publish_final_diagnostics(std::int64_t now_ns, const DeadlineStats& deadline);

  // Every source finished and its ring empty: the run is over.
  bool sources_done() const;
  // Lockstep: every source has delivered everything up to t_ns (or finished).
  bool sources_reached(std::int64_t t_ns) const;
  bool any_source_full() const;
  // Earliest record waiting in any ring (INT64_MAX when none).
  std::int64_t earliest_pending_ns() const;

  const Diagnostics& last_diagnostics() const { return diag_; }
  std::uint64_t diagnostics_composed() const { return diag_count_; }
  // Between cycles only (the estimator thread): the estimators after a reload. Their names and
  // the guards whose fault counts the diagnostics report come with the supervisor's set.
  void set_supervisor(Supervisor* supervisor);
  bool has_published() const { return published_ > 0; }
  const NavState& last_nav() const { return last_nav_; }
  std::uint64_t cycles_published() const { return published_; }
  void set_realtime(std::uint8_t flags, std::uint8_t priority) {
    params_.realtime_flags = flags;
    params_.priority = priority;
  }

 private:
  void feed(const SensorRecord& r);
  void count_resets(NavState& nav);
  void forward(const OutputRecord& r);
  void compose_diagnostics(std::int64_t now_ns, const DeadlineStats& deadline, bool final);
  void compose_source(std::size_t i, std::int64_t now_ns, double interval_s, bool final);
  void compose_sink(std::size_t i, bool final);
  void wait_for_room(SinkChannel& sink, RecordKind kind);

  std::span<SourceChannel* const> sources_;
  std::span<SinkChannel* const> sinks_;
  Supervisor* supervisor_;
  StageParams params_;
  const std::atomic<bool>& stop_;

  OutputRecord scratch_{};  // reused: OutputRecord is large, keep it off the stack per record
  Diagnostics diag_{};
  NavState last_nav_{};
  std::int64_t next_diag_ns_ = 0;
  std::int64_t last_diag_ns_ = 0;
  bool have_imu_ = false;
  UtcMapping utc_;  // the published UTC, from the latest GNSS fix with a date
  std::uint64_t published_ = 0;
  std::uint8_t reset_counter_ = 0;     // published; wraps at 256
  std::uint32_t seen_resets_ = 0;      // supervisor_->published_resets() at the previous output
  std::uint8_t seen_own_reset_ = 0;    // the active estimator's own reset_counter then
  bool estimators_changed_ = false;    // set_supervisor() since the previous output
  std::uint64_t diag_count_ = 0;
  std::uint64_t consumed_at_report_[kMaxStreams] = {};
  StreamHealth health_[kMaxStreams];
  bool sink_blocked_[kMaxStreams] = {};
  std::uint32_t sink_stalls_[kMaxStreams] = {};
  std::uint64_t sink_dropped_seen_[kMaxStreams] = {};
};

}  // namespace insd::core
