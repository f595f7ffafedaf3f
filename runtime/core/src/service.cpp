#include "insd/core/service.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <type_traits>

#include <spdlog/spdlog.h>

#include "insd/alignment_text.hpp"
#include "insd/core/accounting.hpp"
#include "insd/core/realtime.hpp"
#include "insd/loader/file_safety.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/time.hpp"

namespace insd::core {
namespace {

timespec to_timespec(std::int64_t ns) {
  return timespec{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}

template <class T>
constexpr PluginKind kind_of() {
  if constexpr (std::is_same_v<T, Source>) return PluginKind::kSource;
  else if constexpr (std::is_same_v<T, Estimator>) return PluginKind::kEstimator;
  else return PluginKind::kSink;
}

// Finds, instantiates and configures one plugin; every failure is a Status that names the
// instance (cfg.instance_name), a configure() that throws included.
template <class T>
Status make_plugin(loader::PluginLoader& loader, const std::string& plugin, const PluginConfig& cfg,
                   loader::PluginPtr<T>& out) {
  std::string err;
  const PluginDescriptor* d = loader.load(plugin, kind_of<T>(), err);
  if (d == nullptr) return Status::error(err);
  out = loader::PluginLoader::instantiate<T>(*d);
  if (!out)
    return Status::error("could not instantiate " + std::string(loader::kind_name(kind_of<T>())) + " plugin '" +
                         plugin + "'");
  const std::string instance(cfg.instance_name);
  try {
    const Status st = out->configure(cfg);
    if (!st) return Status::error(instance + ": " + st.message());
  } catch (const std::exception& e) {
    return Status::error(instance + ": configure threw: " + e.what());
  }
  return Status::ok();
}

SourceCalibration to_core(const config::Calibration& c, const Vec3& mounting_deg) {
  SourceCalibration out;
  for (int i = 0; i < 3; ++i) {
    out.mag_offset_uT[i] = c.mag_offset_uT[static_cast<std::size_t>(i)];
    out.gyro_bias_rad_s[i] = c.gyro_bias_rad_s[static_cast<std::size_t>(i)];
    out.accel_offset_m_s2[i] = c.accel_offset_m_s2[static_cast<std::size_t>(i)];
    out.accel_scale[i] = c.accel_scale[static_cast<std::size_t>(i)];
    out.mounting_rpy_rad[i] = navmath::deg_to_rad(mounting_deg[static_cast<std::size_t>(i)]);
    for (int j = 0; j < 3; ++j)
      out.mag_soft_iron(i, j) = c.mag_soft_iron[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  }
  return out;
}

const char* reason_name(std::uint8_t r) {
  switch (static_cast<FailoverReason>(r)) {
    case FailoverReason::kNone: return "none";
    case FailoverReason::kNonFinite: return "non-finite state";
    case FailoverReason::kQuaternionNorm: return "quaternion not unit";
    case FailoverReason::kCovariance: return "covariance not positive or unbounded";
    case FailoverReason::kInnovations: return "innovation tests failing";
    case FailoverReason::kDisagreement: return "disagrees with the fallback";
    case FailoverReason::kUpdateTime: return "update too slow";
    case FailoverReason::kForced: return "forced";
    case FailoverReason::kRecovered: return "primary recovered";
  }
  return "unknown";
}

}  // namespace

Service::Service(config::ServiceConfig config, loader::PluginLoader& loader)
    : config_(std::move(config)), loader_(loader) {}

Service::~Service() {
  request_stop();
  shutdown();
}

void Service::add_sink(std::string name, std::unique_ptr<Sink> sink, std::size_t ring_capacity) {
  auto worker = std::make_shared<SinkWorker>();
  worker->sink = sink.get();
  worker->owned = std::move(sink);
  worker->channel = std::make_unique<SinkChannel>(std::move(name), ring_capacity, 0);
  sinks_.push_back(std::move(worker));
}

Status Service::build() {
  // Sources first: lockstep is decided by what they can do, and they tell the estimators the site.
  SiteInfo site{};
  bool all_fast = !config_.sources.empty();
  for (std::size_t i = 0; i < config_.sources.size(); ++i) {
    const auto& sc = config_.sources[i];
    SourceSlot slot;
    const std::string instance = "source[" + std::to_string(i) + "] " + sc.name;
    if (Status st = make_plugin(loader_, sc.plugin, PluginConfig{sc.options, instance, config_.path, {}}, slot.plugin);
        !st)
      return st;
    if (i == 0) site = slot.plugin->site_info();
    all_fast = all_fast && slot.plugin->as_fast_as_possible();
    slot.required = sc.required;
    slot.priority = sc.priority;
    slot.cpu = sc.cpu;
    sources_.push_back(std::move(slot));
  }
  const std::string& mode = config_.runtime.mode;
  lockstep_ = mode == "lockstep" || (mode == "auto" && all_fast);
  if (mode == "lockstep" && !all_fast)
    return Status::error("[runtime] mode = \"lockstep\" needs every source to run as fast as possible "
                         "(sim or replay with speed = \"max\")");
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    const auto& sc = config_.sources[i];
    sources_[i].channel = std::make_unique<SourceChannel>(
        sc.name.empty() ? sc.plugin : sc.name, static_cast<std::uint16_t>(i), sc.ring_capacity,
        lockstep_, sources_stop_);
    sources_[i].channel->calibrator = Calibrator(to_core(sc.calibration, sc.mounting_deg));
    source_channels_.push_back(sources_[i].channel.get());
  }

  // Estimators.
  site_ = site;
  if (!config_.estimator.primary.empty()) {
    std::unique_ptr<LoadedEstimators> set;
    if (Status st = make_estimator_set(config_.estimator, set); !st) return st;
    // A restart in flight starts from the biases the last run learnt, not from zero.
    state_ = make_state_keeper(config_, loader_);
    state_->restore(set->set);
    current_set_.store(set.release(), std::memory_order_release);
  }

  // Sinks from the config (sinks added in code are already in sinks_).
  std::vector<std::shared_ptr<SinkWorker>> configured;
  for (std::size_t i = 0; i < config_.sinks.size(); ++i) {
    const auto& kc = config_.sinks[i];
    auto worker = std::make_shared<SinkWorker>();
    SinkWorker& slot = *worker;
    const std::string instance = "sink[" + std::to_string(i) + "] " + kc.name;
    if (Status st = make_plugin(loader_, kc.plugin, PluginConfig{kc.options, instance, config_.path, site}, slot.plugin);
        !st)
      return st;
    slot.sink = slot.plugin.get();
    slot.channel = std::make_unique<SinkChannel>(kc.name.empty() ? kc.plugin : kc.name,
                                                 kc.ring_capacity, slot.sink->wanted_kinds());
    slot.priority = kc.priority;
    slot.cpu = kc.cpu;
    configured.push_back(std::move(worker));
  }
  for (auto& s : sinks_) s->channel->wanted = s->sink->wanted_kinds();
  for (auto& s : configured) sinks_.push_back(std::move(s));
  for (auto& s : sinks_) {
    s->lockstep = lockstep_;
    sink_channels_.push_back(s->channel.get());
  }
  source_reject_reported_.assign(sources_.size(), false);
  built_ = true;
  return Status::ok();
}

Status Service::make_estimator_set(const config::EstimatorConfig& ec, std::unique_ptr<LoadedEstimators>& out) {
  SiteInfo site = site_;
  if (std::isfinite(ec.declination_deg)) site.declination_rad = navmath::deg_to_rad(ec.declination_deg);
  if (ec.vehicle) site.vehicle = *ec.vehicle;
  auto e = std::make_unique<LoadedEstimators>();
  e->primary_name = ec.primary;
  e->fallback_name = ec.fallback;
  if (Status st = make_plugin(loader_, ec.primary,
                              PluginConfig{ec.primary_options, "estimator " + ec.primary, config_.path, site}, e->primary);
      !st)
    return st;
  if (!ec.fallback.empty()) {
    if (Status st = make_plugin(loader_, ec.fallback,
                                PluginConfig{ec.fallback_options, "estimator " + ec.fallback, config_.path, site},
                                e->fallback);
        !st)
      return st;
  }
  e->primary_guard = std::make_unique<GuardedEstimator>(*e->primary, e->primary_name);
  e->set.primary = {e->primary.get(), e->primary_guard.get(), e->primary_guard.get(), e->primary_name.c_str()};
  if (e->fallback) {
    e->fallback_guard = std::make_unique<GuardedEstimator>(*e->fallback, e->fallback_name);
    e->set.fallback = {e->fallback.get(), e->fallback_guard.get(), e->fallback_guard.get(), e->fallback_name.c_str()};
  }
  e->supervisor = std::make_unique<Supervisor>(e->set, SupervisorParams(ec.supervisor, lockstep_));
  out = std::move(e);
  return Status::ok();
}

bool Service::reload(const std::string& path) {
  if (!allow_unsafe_config_) {
    if (const std::string unsafe = loader::check_config_file_safety(path); !unsafe.empty()) {
      spdlog::error("reload: {}; the running configuration stays", unsafe);
      return false;
    }
  }
  config::LoadResult loaded = config::load_service_config(path, loader_);
  if (!loaded.config) {
    spdlog::error("reload: {} is not valid; the running configuration stays:\n{}", path,
                  config::format_issues(loaded.issues));
    return false;
  }
  const config::EstimatorConfig& ec = loaded.config->estimator;
  if (ec.primary.empty()) {
    spdlog::error("reload: the new configuration has no estimator; the running one stays");
    return false;
  }
  std::unique_ptr<LoadedEstimators> set;
  if (Status st = make_estimator_set(ec, set); !st) {
    spdlog::error("reload: {}; the running estimators stay", st.message());
    return false;
  }
  if (loaded.config->sources.size() != config_.sources.size() || loaded.config->sinks.size() != config_.sinks.size())
    spdlog::warn("reload: sources and sinks are not changed by a reload (restart the service for that)");
  // Hand the new set to the estimator thread, which swaps it in at a cycle boundary.
  delete pending_set_.exchange(set.release(), std::memory_order_acq_rel);  // a reload not yet taken
  spdlog::info("reload: estimators {}{} configured; swapping at the next cycle", ec.primary,
               ec.fallback.empty() ? "" : " + " + ec.fallback);
  return true;
}

void Service::collect_retired_sets() {
  delete retired_set_.exchange(nullptr, std::memory_order_acq_rel);
}

// On the estimator thread, between cycles: the new estimators start from the last published
// estimate, so the attitude stays continuous across the swap.
void Service::take_pending_set(EstimatorStage& stage) {
  LoadedEstimators* next = pending_set_.exchange(nullptr, std::memory_order_acq_rel);
  if (next == nullptr) return;
  if (retired_set_.load(std::memory_order_acquire) != nullptr) {
    // The main thread has not freed the previous one yet: try again next cycle.
    pending_set_.store(next, std::memory_order_release);
    return;
  }
  LoadedEstimators* old = current_set_.load(std::memory_order_relaxed);
  if (stage.has_published()) {
    next->primary->reinitialise(stage.last_nav());
    if (next->fallback) next->fallback->reinitialise(stage.last_nav());
  }
  stage.set_supervisor(next->supervisor.get());
  current_set_.store(next, std::memory_order_release);
  retired_set_.store(old, std::memory_order_release);
  swaps_.fetch_add(1, std::memory_order_relaxed);
}

// On the estimator thread, after each published cycle: the estimators' learnt state, copied for
// the main thread to save (StateKeeper::capture: no I/O, no allocation).
void Service::capture_state() {
  LoadedEstimators* set = current_set_.load(std::memory_order_relaxed);
  if (state_ && set) state_->capture(set->set);
}

Supervisor* Service::supervisor() {
  LoadedEstimators* set = current_set_.load(std::memory_order_acquire);
  return set ? set->supervisor.get() : nullptr;
}

Status Service::start() {
  if (!built_) return Status::error("start() before build()");
  // Create spdlog's registry and default logger here, before any worker exists. Its lazy
  // construction is guarded inside libspdlog; created first from several threads at once, the
  // workers would read it without a happens-before edge that ThreadSanitizer can see.
  (void)spdlog::default_logger_raw();
  for (auto& w : sinks_) sink_threads_.push_back(start_sink_worker(w));
  estimator_ = start_thread(kEstimatorStackBytes, [this] { estimator_thread(); });
  // Report what the estimator thread really obtained before the sources start producing.
  while (!rt_report_ready_.load(std::memory_order_acquire)) sleep_for_ns(100'000);
  if (!rt_warning_.empty()) spdlog::warn("estimator thread: {}", rt_warning_);
  for (std::size_t i = 0; i < sources_.size(); ++i)
    sources_[i].thread = start_thread(kWorkerStackBytes, [this, i] { source_thread(i); });
  spdlog::info("insd running: {} source(s), {} sink(s), estimator {}{}, {} mode at {} Hz", sources_.size(),
               sinks_.size(), config_.estimator.primary.empty() ? "none" : config_.estimator.primary,
               config_.estimator.fallback.empty() ? "" : " (fallback " + config_.estimator.fallback + ")",
               lockstep_ ? "lockstep" : "real-time", config_.runtime.rate_hz);
  return Status::ok();
}

void Service::source_thread(std::size_t i) {
  SourceSlot& slot = sources_[i];
  name_current_thread(("src:" + slot.channel->name()).c_str());
  if (slot.priority > 0 || slot.cpu >= 0) {
    const RealtimeOutcome rt = make_current_thread_realtime(slot.priority, slot.cpu);
    if (!rt.warning.empty()) spdlog::warn("source {}: {}", slot.channel->name(), rt.warning);
  }
  Status st = Status::ok();
  try {
    st = slot.plugin->run(*slot.channel);
  } catch (const std::exception& e) {
    st = Status::error(std::string("threw: ") + e.what());
  } catch (...) {
    st = Status::error("threw an unknown exception");
  }
  if (!st) {
    slot.channel->failed.store(true, std::memory_order_relaxed);
    const std::string what = "source[" + std::to_string(i) + "] '" + slot.channel->name() + "' (plugin " +
                             config_.sources[i].plugin + ") failed: " + st.message();
    if (slot.required) {
      spdlog::critical("{}; it is required, so insd stops (set required = false in its [[source]] table "
                       "to run on without it)", what);
      fatal_.store(true, std::memory_order_relaxed);
      request_stop();
    } else {
      spdlog::error("{}; it is not required: flagged failed in the diagnostics, the rest goes on", what);
    }
  }
  slot.channel->finished.store(true, std::memory_order_release);
}

void Service::estimator_thread() {
  name_current_thread("insd-estimator");
  const RealtimeOutcome rt = make_current_thread_realtime(config_.runtime.priority, config_.runtime.cpu);
  rt_warning_ = rt.warning;
  prefault_stack();
  std::uint8_t flags = 0;
  if (rt.fifo) flags |= kRtFifo;
  if (rt.affinity) flags |= kRtAffinity;
  if (memory_locked_) flags |= kRtMemoryLocked;
  rt_report_ready_.store(true, std::memory_order_release);

  StageParams params;
  params.diagnostics_period_ns = static_cast<std::int64_t>(config_.runtime.diagnostics_period_s * 1e9);
  params.lockstep = lockstep_;
  params.realtime_flags = flags;
  params.priority = static_cast<std::uint8_t>(rt.priority);
  LoadedEstimators* set = current_set_.load(std::memory_order_acquire);
  EstimatorStage stage(source_channels_, sink_channels_, set ? set->supervisor.get() : nullptr, params, estimator_stop_);
  if (lockstep_)
    lockstep_loop(stage);
  else
    realtime_loop(stage);
  estimator_done_.store(true, std::memory_order_release);
}

void Service::realtime_loop(EstimatorStage& stage) {
  const auto period_ns = static_cast<std::int64_t>(1e9 / config_.runtime.rate_hz);
  DeadlineMonitor monitor(period_ns);
  std::int64_t next = (monotonic_ns() / period_ns + 1) * period_ns;
  while (!estimator_stop_.load(std::memory_order_relaxed)) {
    const timespec ts = to_timespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t woke = monotonic_ns();
    take_pending_set(stage);
    stage.drain(std::numeric_limits<std::int64_t>::max());
    const std::int64_t end = finish_cycle(stage, monitor, woke, next, woke);
    next = monitor.next_wakeup(next, end);
    if (stage.sources_done()) break;  // e.g. a real-time replay reached its end
  }
  // Records already read from the sensors reach the sinks, with one last estimate.
  stage.drain(std::numeric_limits<std::int64_t>::max());
  stage.publish(monotonic_ns(), monitor.stats());
  finish_run(stage, monitor, monotonic_ns());
}

std::int64_t Service::finish_cycle(EstimatorStage& stage, DeadlineMonitor& monitor, std::int64_t publish_t_ns,
                                   std::int64_t scheduled_ns, std::int64_t woke_ns) {
  stage.publish(publish_t_ns, monitor.stats());
  note_alignment(stage.last_nav());
  capture_state();
  if (stage.diagnostics_composed() != diag_seen_) {
    diag_seen_ = stage.diagnostics_composed();
    diag_out_.try_push(stage.last_diagnostics());
  }
  if (hooks_.on_cycle) hooks_.on_cycle(stage.cycles_published());
  const std::int64_t end = monotonic_ns();
  last_cycle_ns_.store(end, std::memory_order_relaxed);
  monitor.record(scheduled_ns, woke_ns, end);
  return end;
}

void Service::finish_run(EstimatorStage& stage, const DeadlineMonitor& monitor, std::int64_t t_ns) {
  stage.publish_final_diagnostics(t_ns, monitor.stats());
  diag_out_.try_push(stage.last_diagnostics());
}

void Service::lockstep_loop(EstimatorStage& stage) {
  const auto period_ns = static_cast<std::int64_t>(1e9 / config_.runtime.rate_hz);
  DeadlineMonitor monitor(period_ns);
  // The data's clock starts at the first record of any source.
  while (!estimator_stop_.load(std::memory_order_relaxed) && !stage.sources_done() &&
         !(stage.sources_reached(std::numeric_limits<std::int64_t>::min() + 1) &&
           stage.earliest_pending_ns() != std::numeric_limits<std::int64_t>::max()))
    lockstep_backoff();
  const std::int64_t t0 = stage.earliest_pending_ns();
  std::int64_t cycle_end = t0 == std::numeric_limits<std::int64_t>::max()
                               ? 0
                               : (t0 / period_ns + 1) * period_ns;
  while (!estimator_stop_.load(std::memory_order_relaxed)) {
    const bool ready = stage.sources_reached(cycle_end);
    if (!ready && !stage.any_source_full()) {
      lockstep_backoff();
      continue;
    }
    const std::int64_t start = monotonic_ns();
    take_pending_set(stage);
    stage.drain(cycle_end);
    if (!ready) continue;  // a full ring was relieved; the cycle is not complete yet
    // Wake-up latency has no meaning on the data's clock; execution time does.
    finish_cycle(stage, monitor, cycle_end, start, start);
    cycle_end += period_ns;
    if (stage.sources_done()) break;
  }
  // Stopped early (signal, duration): the sources have all returned by now, so what is left in
  // their rings is all there will be. Delivered, not silently left behind, so the accounting
  // adds up (a run that reached its end has nothing left here).
  stage.drain(std::numeric_limits<std::int64_t>::max());
  finish_run(stage, monitor, cycle_end);
}

bool Service::pipeline_healthy() const {
  const std::int64_t last = last_cycle_ns_.load(std::memory_order_relaxed);
  if (last == 0 || monotonic_ns() - last > 500'000'000) return false;  // the cycle has stalled
  // A required source gone silent: the estimator coasts on nothing measured (systemd restarts us).
  for (std::size_t i = 0; i < sources_.size() && i < last_diag_.n_sources; ++i) {
    if (sources_[i].required && (last_diag_.sources[i].flags & kStreamStale)) return false;
  }
  // Most of the last report interval's cycles on time.
  const std::uint64_t cycles = last_diag_.deadline.cycles - prev_diag_.deadline.cycles;
  const std::uint64_t misses = last_diag_.deadline.misses - prev_diag_.deadline.misses;
  return cycles == 0 || misses * 2 <= cycles;
}

// On the estimator thread: the published estimate has aligned (from none to a kind), for the main
// thread to log. A failover from one aligned estimator to another is no new alignment; a reset to
// none is, once it aligns again. One word (kind, a sequence number, the data time since the first
// estimate in ms), so it is never read half-written; the thread only stores it.
void Service::note_alignment(const NavState& nav) {
  if (!first_nav_seen_ && nav.t_ns != 0) {
    first_nav_seen_ = true;
    first_nav_t_ns_ = nav.t_ns;
  }
  const bool aligned = nav.alignment != 0;
  if (aligned == published_aligned_) return;
  published_aligned_ = aligned;
  if (!aligned) return;
  const auto after_ms = static_cast<std::uint64_t>(std::max<std::int64_t>(0, nav.t_ns - first_nav_t_ns_) / 1'000'000);
  ++alignment_seq_;
  alignment_note_.store((after_ms << 16) | (std::uint64_t{alignment_seq_} << 8) | nav.alignment,
                        std::memory_order_release);
}

void Service::log_alignment() {
  const std::uint64_t note = alignment_note_.load(std::memory_order_acquire);
  if (note == logged_alignment_note_) return;
  logged_alignment_note_ = note;
  const std::string_view kind = alignment_name(static_cast<std::uint8_t>(note & 0xffu));
  spdlog::info("estimate aligned ({}) after {:.1f} s of data", kind, static_cast<double>(note >> 16) * 1e-3);
}

void Service::log_new_diagnostics() {
  log_alignment();
  Diagnostics d;
  while (diag_out_.try_pop(d)) {
    prev_diag_ = last_diag_;
    last_diag_ = d;
    if (d.deadline.misses > logged_misses_) {
      spdlog::warn("estimator cycle: {} deadline miss(es) so far ({} skipped periods, longest run {})",
                   d.deadline.misses, d.deadline.skipped_periods, d.deadline.longest_miss_run);
      logged_misses_ = d.deadline.misses;
    }
    if (d.failovers != logged_failovers_) {
      spdlog::warn("supervisor: now publishing the {} estimator ({}): {}", d.active ? "fallback" : "primary",
                   d.active ? d.fallback : d.primary, reason_name(d.failover_reason));
      logged_failovers_ = d.failovers;
    }
  }
}

Diagnostics Service::latest_diagnostics() const { return last_diag_; }

int Service::run_until_stopped(double duration_s) {
  constexpr std::int64_t kTickNs = 50'000'000;
  const std::int64_t deadline = duration_s > 0 ? monotonic_ns() + static_cast<std::int64_t>(duration_s * 1e9) : 0;
  while (!stop_requested_.load(std::memory_order_relaxed)) {
    if (hooks_.wait)
      hooks_.wait(kTickNs);
    else
      sleep_for_ns(kTickNs);
    collect_retired_sets();
    log_new_diagnostics();
    if (state_) state_->tick(monotonic_ns());
    report_new_faults();
    if (hooks_.on_tick) hooks_.on_tick(pipeline_healthy());
    if (deadline != 0 && monotonic_ns() >= deadline) break;
    if (estimator_done_.load(std::memory_order_acquire)) break;  // data exhausted
  }
  if (hooks_.on_stopping) hooks_.on_stopping();
  shutdown();
  log_new_diagnostics();
  report_new_faults();
  return fatal_.load() ? 1 : 0;
}

// Every ring's final counts once all threads have stopped; the run's books must balance.
void Service::check_final_accounting() {
  Diagnostics& d = final_accounting_;
  d.n_sources = static_cast<std::uint8_t>(std::min<std::size_t>(sources_.size(), kMaxStreams));
  for (std::size_t i = 0; i < d.n_sources; ++i) {
    d.sources[i] = final_counts(*sources_[i].channel);
    if (const std::string e = accounting_error("source", d.sources[i]); !e.empty()) spdlog::error("accounting: {}", e);
  }
  d.n_sinks = static_cast<std::uint8_t>(std::min<std::size_t>(sinks_.size(), kMaxStreams));
  for (std::size_t i = 0; i < d.n_sinks; ++i) {
    d.sinks[i] = final_counts(*sinks_[i]->channel);
    if (const std::string e = accounting_error("sink", d.sinks[i]); !e.empty()) spdlog::error("accounting: {}", e);
  }
}

// On the main thread: the faults the worker threads only counted, each reported once with the
// plugin's name.
void Service::report_new_faults() {
  for (std::size_t i = 0; i < sources_.size() && i < source_reject_reported_.size(); ++i) {
    const SourceChannel& ch = *sources_[i].channel;
    const auto why = static_cast<RejectReason>(ch.first_reject.load(std::memory_order_acquire));
    if (why == RejectReason::kNone || source_reject_reported_[i]) continue;
    source_reject_reported_[i] = true;
    spdlog::error("source[{}] '{}' (plugin {}): refusing its records with a {} (first at t = {} ns); "
                  "they never reach the estimators and are counted in the diagnostics "
                  "(malformed / rejected / time_rejected)",
                  i, ch.name(), config_.sources[i].plugin, reject_reason_name(why),
                  ch.first_reject_t_ns.load(std::memory_order_relaxed));
  }
  LoadedEstimators* set = current_set_.load(std::memory_order_acquire);
  if (set == nullptr) return;
  for (GuardedEstimator* g : {set->primary_guard.get(), set->fallback_guard.get()}) {
    if (g == nullptr) continue;
    const std::string first = g->take_first_report();
    if (!first.empty())
      spdlog::error("estimator {} {}; it is treated as unhealthy (the supervisor fails over to the "
                    "fallback where there is one); further faults are only counted", g->name(), first);
  }
}

void Service::shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  sources_stop_.store(true, std::memory_order_relaxed);
  for (auto& s : sources_)
    if (s.thread.joinable()) s.thread.join();
  estimator_stop_.store(true, std::memory_order_relaxed);
  if (estimator_.joinable()) estimator_.join();
  estimator_done_.store(true, std::memory_order_release);
  // After the estimator thread, before the estimators go: the state they end with is kept.
  if (LoadedEstimators* set = current_set_.load(std::memory_order_acquire); state_ && set)
    state_->save_final(set->set);
  // A sink blocked for ever must not hang the shutdown: waited for, then abandoned.
  stop_sink_workers(sinks_, sink_threads_, sink_stop_timeout_ns_);
  if (built_) check_final_accounting();
  collect_retired_sets();
  delete pending_set_.exchange(nullptr);
  // Sinks first (above), then the estimators: nothing uses them any more.
  delete current_set_.exchange(nullptr);
}

}  // namespace insd::core
