#include "insd/core/estimator_stage.hpp"

#include <algorithm>
#include <limits>

#include "insd/fixed_name.hpp"
#include "insd/time.hpp"

namespace insd::core {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

}  // namespace

EstimatorStage::EstimatorStage(std::span<SourceChannel* const> sources,
                               std::span<SinkChannel* const> sinks, Supervisor* supervisor,
                               const StageParams& params, const std::atomic<bool>& stop)
    : sources_(sources), sinks_(sinks), supervisor_(nullptr), params_(params), stop_(stop) {
  set_supervisor(supervisor);
}

std::size_t EstimatorStage::drain(std::int64_t horizon_ns) {
  std::size_t budget = 0;
  for (SourceChannel* s : sources_) budget += s->ring.capacity();
  std::size_t taken = 0;
  while (taken < budget) {
    // k-way merge: the oldest front record among the rings, ties to the lower source index.
    SourceChannel* best = nullptr;
    std::int64_t best_t = kNever;
    for (SourceChannel* s : sources_) {
      const SensorRecord* f = s->ring.front();
      if (f != nullptr && f->t_ns() < best_t) {
        best = s;
        best_t = f->t_ns();
      }
    }
    if (best == nullptr || best_t > horizon_ns) break;
    SensorRecord r = *best->ring.front();
    best->ring.pop();
    const std::size_t idx = static_cast<std::size_t>(best->source_id());
    if (idx < kMaxStreams) health_[idx].on_record(best_t);
    best->calibrator.apply(r);
    feed(r);
    ++taken;
  }
  return taken;
}

void EstimatorStage::feed(const SensorRecord& r) {
  scratch_.kind = r.kind;
  switch (r.kind) {
    case RecordKind::kImu:
      have_imu_ = true;
      if (supervisor_) supervisor_->on_imu(r.imu);
      scratch_.imu = r.imu;
      break;
    case RecordKind::kMag:
      if (supervisor_) supervisor_->on_mag(r.mag);
      scratch_.mag = r.mag;
      break;
    case RecordKind::kGnss:
      utc_.observe(r.gnss);
      if (supervisor_) supervisor_->on_gnss(r.gnss);
      scratch_.gnss = r.gnss;
      break;
    case RecordKind::kTruth:
      scratch_.truth = r.truth;
      break;
    case RecordKind::kBaro:
      if (supervisor_) supervisor_->on_baro(r.baro);
      scratch_.baro = r.baro;
      break;
    default:
      return;
  }
  forward(scratch_);
}

// NavState.reset_counter as published: one step for every output that does not continue the
// previous one. Another estimator published (failover, switch back, the new set of a reload),
// one the supervisor re-initialised, or the active estimator's own reset (an estimator may step
// its own reset_counter when it realigns or resets its position). Wraps at 256, as PX4's does.
void EstimatorStage::count_resets(NavState& nav) {
  const std::uint8_t own = nav.reset_counter;
  const std::uint32_t made = supervisor_->published_resets();
  if (published_ > 0 && (estimators_changed_ || made != seen_resets_ || own != seen_own_reset_)) ++reset_counter_;
  estimators_changed_ = false;
  seen_resets_ = made;
  seen_own_reset_ = own;
  nav.reset_counter = reset_counter_;
}

void EstimatorStage::forward(const OutputRecord& r) {
  const std::uint32_t bit = kind_bit(r.kind);
  for (SinkChannel* sink : sinks_) {
    if ((sink->wanted & bit) == 0) continue;
    sink->offered.fetch_add(1, std::memory_order_relaxed);
    if (params_.lockstep && !sink->stalled) wait_for_room(*sink, r.kind);
    if (sink->try_push(r)) sink->stalled = false;  // it took records again: wait for it again
  }
}

// Deterministic runs lose nothing: wait for the sink, bounded by the stop flag and by its
// patience with a sink that takes nothing at all.
void EstimatorStage::wait_for_room(SinkChannel& sink, RecordKind kind) {
  std::int64_t since_ns = 0;
  std::uint64_t popped = sink.ring.popped();
  while (!sink.has_space(kind) && !stop_.load(std::memory_order_relaxed) &&
         !sink.finished.load(std::memory_order_relaxed)) {
    const std::int64_t now = monotonic_ns();
    if (since_ns == 0 || sink.ring.popped() != popped) {
      since_ns = now;
      popped = sink.ring.popped();
    } else if (now - since_ns > kLockstepSinkPatienceNs) {
      sink.stalled = true;
      return;
    }
    lockstep_backoff();
  }
}

void EstimatorStage::publish(std::int64_t now_ns, const DeadlineStats& deadline) {
  if (supervisor_ && have_imu_) {
    scratch_.kind = RecordKind::kNav;
    NavState& nav = scratch_.nav;
    supervisor_->output(nav);
    count_resets(nav);
    utc_.stamp(nav, !params_.lockstep);
    last_nav_ = nav;
    forward(scratch_);
    ++published_;
  }
  if (next_diag_ns_ == 0) next_diag_ns_ = now_ns + params_.diagnostics_period_ns;
  if (now_ns >= next_diag_ns_) {
    compose_diagnostics(now_ns, deadline, false);
    ++diag_count_;
    scratch_.kind = RecordKind::kDiagnostics;
    scratch_.diag = diag_;
    forward(scratch_);
    next_diag_ns_ += params_.diagnostics_period_ns;
    if (next_diag_ns_ <= now_ns) next_diag_ns_ = now_ns + params_.diagnostics_period_ns;
  }
}

void EstimatorStage::publish_final_diagnostics(std::int64_t now_ns, const DeadlineStats& deadline) {
  compose_diagnostics(now_ns, deadline, true);
  ++diag_count_;
  scratch_.kind = RecordKind::kDiagnostics;
  scratch_.diag = diag_;
  forward(scratch_);
}

void EstimatorStage::compose_diagnostics(std::int64_t now_ns, const DeadlineStats& deadline, bool final) {
  Diagnostics& d = diag_;
  double interval_s =
      last_diag_ns_ != 0 ? static_cast<double>(now_ns - last_diag_ns_) * 1e-9
                         : static_cast<double>(params_.diagnostics_period_ns) * 1e-9;
  if (!(interval_s > 0.0)) interval_s = static_cast<double>(params_.diagnostics_period_ns) * 1e-9;
  last_diag_ns_ = now_ns;
  d.t_ns = now_ns;
  d.deadline = deadline;
  d.n_sources = static_cast<std::uint8_t>(std::min<std::size_t>(sources_.size(), kMaxStreams));
  for (std::size_t i = 0; i < d.n_sources; ++i) compose_source(i, now_ns, interval_s, final);
  d.n_sinks = static_cast<std::uint8_t>(std::min<std::size_t>(sinks_.size(), kMaxStreams));
  for (std::size_t i = 0; i < d.n_sinks; ++i) compose_sink(i, final);
  d.realtime = params_.realtime_flags | (params_.lockstep ? kRtLockstep : 0);
  d.priority = params_.priority;
  if (supervisor_) {
    d.active = supervisor_->active();
    d.failovers = supervisor_->failovers();
    d.failover_reason = static_cast<std::uint8_t>(supervisor_->last_reason());
    d.primary_health = supervisor_->primary_health();
    d.fallback_health = supervisor_->fallback_health();
  }
  const GuardedEstimator* primary_guard = supervisor_ ? supervisor_->estimators().primary.guard : nullptr;
  const GuardedEstimator* fallback_guard = supervisor_ ? supervisor_->estimators().fallback.guard : nullptr;
  d.primary_faults = primary_guard ? primary_guard->faults() : 0;
  d.fallback_faults = fallback_guard ? fallback_guard->faults() : 0;
}

void EstimatorStage::compose_source(std::size_t i, std::int64_t now_ns, double interval_s, bool final) {
  const SourceChannel& s = *sources_[i];
  StreamStats& st = diag_.sources[i];
  copy_name(st.name, s.name());
  // The outcomes first, the offers last: offered is counted before each outcome, so a reading
  // taken while the source runs never shows more outcomes than offers.
  st.dropped = s.ring.dropped();
  st.rejected = s.rejected.load(std::memory_order_relaxed);
  st.time_rejected = s.time_rejected.load(std::memory_order_relaxed);
  st.consumed = s.ring.popped();
  st.malformed = s.malformed.load(std::memory_order_relaxed);
  st.records_in = s.offered.load(std::memory_order_relaxed);
  st.rate_hz = static_cast<float>(static_cast<double>(st.consumed - consumed_at_report_[i]) / interval_s);
  consumed_at_report_[i] = st.consumed;
  st.flags = 0;
  const bool finished = s.finished.load(std::memory_order_acquire);
  if (finished) st.flags |= kStreamFinished;
  if (s.failed.load(std::memory_order_relaxed)) st.flags |= kStreamFailed;
  health_[i].report(now_ns, st.time_rejected, finished, st);
  if (final && st.records_in != st.consumed + st.dropped + st.rejected) st.flags |= kStreamUnbalanced;
}

void EstimatorStage::compose_sink(std::size_t i, bool final) {
  const SinkChannel& s = *sinks_[i];
  StreamStats& st = diag_.sinks[i];
  copy_name(st.name, s.name);
  st.dropped = s.dropped() + s.abandoned.load(std::memory_order_relaxed);
  const std::uint64_t pushed = s.ring.pushed();
  st.consumed = s.ring.popped();
  st.records_in = s.offered.load(std::memory_order_relaxed);
  st.flags = s.failed.load(std::memory_order_relaxed) ? kStreamFailed : 0;
  if (s.finished.load(std::memory_order_acquire)) st.flags |= kStreamFinished;
  // Sinks run on the wall clock whatever the mode: a consume() stuck that long is a blocked sink.
  const std::int64_t busy_since = s.busy_since_ns.load(std::memory_order_relaxed);
  const bool blocked = busy_since != 0 && monotonic_ns() - busy_since > kSinkBlockedNs;
  if (blocked || s.stalled) st.flags |= kStreamStale;
  if (blocked && !sink_blocked_[i]) ++sink_stalls_[i];
  sink_blocked_[i] = blocked;
  st.stalls = sink_stalls_[i];
  if (st.dropped > sink_dropped_seen_[i]) st.flags |= kStreamDegraded;
  sink_dropped_seen_[i] = st.dropped;
  // A sink's ring still holds records when the final Diagnostics is composed (it is on its way
  // to them): the balance there is offered = pushed + dropped.
  if (final && st.records_in != pushed + s.dropped()) st.flags |= kStreamUnbalanced;
}

void EstimatorStage::set_supervisor(Supervisor* supervisor) {
  estimators_changed_ = supervisor_ != supervisor;
  // A new set (a reload) publishes from its first IMU sample on: before it, its estimate has no
  // time of its own (t_ns 0 from an estimator that has seen nothing), and a cycle that drains no
  // IMU right after the swap (a starved source thread) would publish that.
  if (estimators_changed_) have_imu_ = false;
  supervisor_ = supervisor;
  copy_name(diag_.primary, supervisor ? supervisor->estimators().primary.name : "");
  copy_name(diag_.fallback, supervisor ? supervisor->estimators().fallback.name : "");
}

bool EstimatorStage::sources_done() const {
  // A source that has declared "nothing more, ever" (watermark at the end of time) counts as
  // finished already: otherwise the cycles between that declaration and its thread's return
  // would be a race, and lockstep output would depend on thread timing.
  for (SourceChannel* s : sources_) {
    const bool ended = s->finished.load(std::memory_order_acquire) ||
                       s->watermark.load(std::memory_order_acquire) == kNever;
    if (!ended || s->ring.size_approx() != 0) return false;
  }
  return true;
}

bool EstimatorStage::sources_reached(std::int64_t t_ns) const {
  for (SourceChannel* s : sources_) {
    if (s->finished.load(std::memory_order_acquire)) continue;
    // Strictly past t_ns: records with the same timestamp (an IMU and a magnetometer sample of
    // one instant) may still be on their way, and must land in the same cycle every run.
    if (s->watermark.load(std::memory_order_acquire) <= t_ns) return false;
  }
  return true;
}

bool EstimatorStage::any_source_full() const {
  for (SourceChannel* s : sources_)
    if (s->ring.size_approx() >= s->ring.capacity()) return true;
  return false;
}

std::int64_t EstimatorStage::earliest_pending_ns() const {
  std::int64_t t = kNever;
  for (SourceChannel* s : sources_) {
    const SensorRecord* f = s->ring.front();
    if (f != nullptr) t = std::min(t, f->t_ns());
  }
  return t;
}

}  // namespace insd::core
