#include "insd/core/channels.hpp"

#include "insd/time.hpp"

namespace insd::core {

void lockstep_backoff() { sleep_for_ns(20'000); }

std::int64_t SourceChannel::now_ns() const { return monotonic_ns(); }

void SourceChannel::reject(RejectReason why, std::int64_t t_ns) {
  rejected.fetch_add(1, std::memory_order_relaxed);
  if (why == RejectReason::kTimeBackwards || why == RejectReason::kTimeFarAhead)
    time_rejected.fetch_add(1, std::memory_order_relaxed);
  else
    malformed.fetch_add(1, std::memory_order_relaxed);
  std::uint8_t none = 0;
  if (first_reject.load(std::memory_order_relaxed) == 0) {
    first_reject_t_ns.store(t_ns, std::memory_order_relaxed);
    first_reject.compare_exchange_strong(none, static_cast<std::uint8_t>(why), std::memory_order_release);
  }
}

bool SourceChannel::push(const SensorRecord& record) {
  offered.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t t_ns = record.t_ns();
  if (const RejectReason bad = check_record_values(record); bad != RejectReason::kNone) {
    reject(bad, t_ns);
    return true;
  }
  // A refused timestamp must not move the watermark either: lockstep's clock follows only
  // records that will really be delivered.
  if (const RejectReason late = time_gate_.admit(t_ns); late != RejectReason::kNone) {
    reject(late, t_ns);
    return true;
  }
  if (lockstep_) {
    while (!ring.has_space()) {
      if (stop_requested()) return false;
      lockstep_backoff();
    }
  }
  const bool ok = ring.try_push(record);
  // Published after the record itself (release): a consumer that sees the watermark sees the record.
  watermark.store(t_ns, std::memory_order_release);
  return ok;
}

bool SinkChannel::try_push(const OutputRecord& r) {
  if (r.kind == RecordKind::kDiagnostics) {
    if (!has_space(RecordKind::kDiagnostics)) {
      diag_refused_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    // The payload first: the slot below publishes it (one producer: with room in both rings,
    // both pushes succeed).
    diag_ring.try_push(r.diag);
  }
  return ring.try_push_with([&r](SinkSlot& slot) { pack(r, slot); });
}

bool SinkChannel::try_pop(OutputRecord& out) {
  const SinkSlot* slot = ring.front();
  if (slot == nullptr) return false;
  unpack(*slot, out);
  if (slot->kind == RecordKind::kDiagnostics) diag_ring.try_pop(out.diag);  // pushed before its slot
  ring.pop();
  return true;
}

}  // namespace insd::core
