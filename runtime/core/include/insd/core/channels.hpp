// The two kinds of stage boundary: a source's ring into the estimator stage, and a sink's ring
// out of it, each with the counters the diagnostics report.
//
// Every record a source pushes is checked first (record_check.hpp): non-finite or impossible
// values and timestamps out of the stream's order are refused before the ring and counted, so
// the estimators only ever see sane records in time order.
//
// Real-time mode: a full ring refuses the new record and counts it (nobody ever waits).
// Lockstep mode: the producer waits for space instead, so no record is ever lost and the run is
// deterministic; the wait polls the stop flag, so shutdown is never blocked by a full ring.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <string>

#include "insd/core/calibrator.hpp"
#include "insd/core/record_check.hpp"
#include "insd/core/sink_slot.hpp"
#include "insd/core/spsc_ring.hpp"
#include "insd/plugin.hpp"

namespace insd::core {

// Sleeps ~20 us: the back-off of a lockstep producer waiting for its consumer.
void lockstep_backoff();

class SourceChannel final : public SourceContext {
 public:
  SourceChannel(std::string name, std::uint16_t id, std::size_t capacity, bool lockstep,
                const std::atomic<bool>& stop)
      : ring(capacity), name_(std::move(name)), id_(id), lockstep_(lockstep), stop_(stop) {}

  // A refused record (bad values or time) is counted and reported as taken (true): the source
  // goes on, and in lockstep false keeps its meaning "the service is stopping".
  bool push(const SensorRecord& record) override;
  void count_malformed(std::uint64_t n) override { malformed.fetch_add(n, std::memory_order_relaxed); }
  void advance_watermark(std::int64_t t_ns) override { watermark.store(t_ns, std::memory_order_release); }
  bool stop_requested() const override { return stop_.load(std::memory_order_relaxed); }
  bool lockstep() const override { return lockstep_; }
  std::uint16_t source_id() const override { return id_; }
  std::int64_t now_ns() const override;

  const std::string& name() const { return name_; }

  SpscRing<SensorRecord> ring;
  Calibrator calibrator;
  // No record older than this is still to come (lockstep's clock).
  std::atomic<std::int64_t> watermark{std::numeric_limits<std::int64_t>::min()};
  std::atomic<bool> finished{false};  // run() returned: nothing more will be pushed
  std::atomic<bool> failed{false};
  std::atomic<std::uint64_t> malformed{0};
  std::atomic<std::uint64_t> offered{0};        // every push() call: records_in of the stream
  std::atomic<std::uint64_t> rejected{0};       // refused by the checks (values or time)
  std::atomic<std::uint64_t> time_rejected{0};  // of which: time
  // The first refusal's reason (RejectReason), for one message from a non-real-time thread.
  std::atomic<std::uint8_t> first_reject{0};
  std::atomic<std::int64_t> first_reject_t_ns{0};

 private:
  void reject(RejectReason why, std::int64_t t_ns);

  TimeGate time_gate_;  // producer side only
  std::string name_;
  std::uint16_t id_;
  bool lockstep_;
  const std::atomic<bool>& stop_;
};

// A sink's boundary: `ring` holds every record in order as a SinkSlot (sink_slot.hpp: sized by
// NavState, not by the 2.1 KB Diagnostics), and a Diagnostics' payload waits in `diag_ring`
// while its slot in `ring` keeps its place. ring's counters count every record, Diagnostics
// included; a Diagnostics refused for want of room in either is counted in dropped() too.
struct SinkChannel {
  // Diagnostics come once a diagnostics period (1 s by default): 16 of them is a backlog of more
  // seconds than `ring` holds of the other records at the default rates.
  static constexpr std::size_t kDiagCapacity = 16;

  SinkChannel(std::string sink_name, std::size_t capacity, std::uint32_t kinds)
      : ring(capacity), diag_ring(kDiagCapacity), name(std::move(sink_name)), wanted(kinds) {}

  // Estimator side. True when a record of this kind would be taken now.
  bool has_space(RecordKind kind) {
    return ring.has_space() && (kind != RecordKind::kDiagnostics || diag_ring.has_space());
  }
  // Copies the record's own bytes in; false (counted in dropped()) when there is no room.
  bool try_push(const OutputRecord& r);
  // Sink side: the oldest record into `out` (only its kind and payload are written).
  bool try_pop(OutputRecord& out);
  std::uint64_t dropped() const { return ring.dropped() + diag_refused_.load(std::memory_order_relaxed); }

  SpscRing<SinkSlot> ring;
  SpscRing<Diagnostics> diag_ring;
  std::string name;
  std::uint32_t wanted;
  std::atomic<bool> failed{false};
  std::atomic<bool> finished{false};
  std::atomic<std::uint64_t> offered{0};  // records the estimator tried to push: records_in
  // CLOCK_MONOTONIC start of the consume() in progress, 0 when none: a sink stuck in consume()
  // shows as stale in the diagnostics.
  std::atomic<std::int64_t> busy_since_ns{0};
  // Records still in the ring when shutdown gave up on a blocked sink: lost, counted as dropped.
  std::atomic<std::uint64_t> abandoned{0};
  bool stalled = false;  // estimator thread only: lockstep stopped waiting for this sink

 private:
  std::atomic<std::uint64_t> diag_refused_{0};  // Diagnostics refused (no room in one of the rings)
};

}  // namespace insd::core
