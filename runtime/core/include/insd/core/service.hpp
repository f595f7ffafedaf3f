// The running service: plugin instances, their threads and rings, the estimator loop.
//
//   sources (own threads) --SpscRing--> estimator thread (SCHED_FIFO) --SpscRing--> sinks (own threads)
//
// Lifecycle: build() instantiates and configures every plugin (nothing runs yet); start()
// starts the sinks, then the estimator, then the sources; run_until_stopped() waits for
// request_stop(), the duration, or the end of the data (lockstep), then shuts down in order:
// sources stop, the estimator finishes its cycle and drains, sinks drain and flush. Exit code: 0
// on a clean stop, non-zero when a required plugin failed.
//
// A Service composes plugins; it does not own the process. Signals, the process's memory locking
// and the default stack of library threads belong to the program that embeds it (insd's main:
// process_setup.hpp, and its signal loop in ServiceHooks::wait calling request_stop() and
// reload()); insd-calibrate embeds a Service with neither.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "insd/config/service_config.hpp"
#include "insd/core/channels.hpp"
#include "insd/core/deadline_monitor.hpp"
#include "insd/core/estimator_set.hpp"
#include "insd/core/estimator_stage.hpp"
#include "insd/core/state_keeper.hpp"
#include "insd/core/guarded_estimator.hpp"
#include "insd/core/sink_worker.hpp"
#include "insd/core/supervisor.hpp"
#include "insd/core/thread.hpp"
#include "insd/loader/plugin_loader.hpp"

namespace insd::core {

struct ServiceHooks {
  // Called on the estimator thread after every published cycle (tests count allocations there).
  std::function<void(std::uint64_t cycle)> on_cycle;
  // Called on the main (non-real-time) thread about every 50 ms with the pipeline's health:
  // cycles keep coming and most of the last second's cycles met their deadline. The systemd
  // watchdog is fed from here, so a hung estimator stops the feeding and systemd restarts us.
  std::function<void(bool healthy)> on_tick;
  std::function<void()> on_stopping;   // shutdown begins
  // How the main thread waits between two ticks, at most `max_ns` (a plain sleep when unset).
  // insd's main takes its signals here (sigtimedwait) and calls request_stop() or reload().
  std::function<void(std::int64_t max_ns)> wait;
};

class Service {
 public:
  Service(config::ServiceConfig config, loader::PluginLoader& loader);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Adds a sink built in code (tests, tools), before build().
  void add_sink(std::string name, std::unique_ptr<Sink> sink, std::size_t ring_capacity = 4096);
  void set_hooks(ServiceHooks hooks) { hooks_ = std::move(hooks); }

  Status build();
  Status start();
  // Blocks until request_stop(), `duration_s` of wall time (<= 0: no limit), or the end of the
  // data in lockstep; then stops everything. Returns the process exit code.
  int run_until_stopped(double duration_s);
  // From any thread (a signal loop, a tool's progress check, a failing source).
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }
  // What the process set-up obtained (process_setup.hpp), reported in the diagnostics.
  void set_memory_locked(bool locked) { memory_locked_ = locked; }

  bool lockstep() const { return lockstep_; }
  // The supervisor of the estimators now running (changes after a reload).
  Supervisor* supervisor();
  // Re-reads `path` (insd: on SIGHUP, from the main thread); if it is valid, configures new
  // estimators on the calling thread and hands them to the estimator thread, which swaps them in
  // between two cycles without stopping sources or sinks. A bad config is reported and the
  // running estimators stay. Returns whether the new estimators were accepted.
  bool reload(const std::string& path);
  std::uint64_t estimator_swaps() const { return swaps_.load(std::memory_order_relaxed); }
  // The health the watchdog is fed on (main thread).
  bool pipeline_healthy() const;
  // The latest Diagnostics the estimator produced (copied for the main thread).
  Diagnostics latest_diagnostics() const;
  // After run_until_stopped(): every ring's final counts, taken once all threads have stopped
  // (sinks drained or abandoned), and whether each adds up (kStreamUnbalanced when not).
  const Diagnostics& final_accounting() const { return final_accounting_; }
  // A blocked sink is waited for this long at shutdown before its thread is abandoned.
  void set_sink_stop_timeout(double seconds) { sink_stop_timeout_ns_ = static_cast<std::int64_t>(seconds * 1e9); }
  // reload() re-reads the config only if the file is safe (see loader::check_config_file_safety),
  // unless this is set (the CLI's --allow-unsafe-config, for development).
  void allow_unsafe_config(bool allow) { allow_unsafe_config_ = allow; }

 private:
  void source_thread(std::size_t i);
  void report_new_faults();
  void check_final_accounting();
  void estimator_thread();
  void realtime_loop(EstimatorStage& stage);
  void lockstep_loop(EstimatorStage& stage);
  // The tail both loops share: publish the cycle's estimate, keep the state, hand the main
  // thread a new Diagnostics, time the cycle. Returns when it ended (CLOCK_MONOTONIC).
  std::int64_t finish_cycle(EstimatorStage& stage, DeadlineMonitor& monitor, std::int64_t publish_t_ns,
                            std::int64_t scheduled_ns, std::int64_t woke_ns);
  // After either loop: what is left in the rings, and the run's final Diagnostics.
  void finish_run(EstimatorStage& stage, const DeadlineMonitor& monitor, std::int64_t t_ns);
  void shutdown();
  void log_new_diagnostics();

  config::ServiceConfig config_;
  loader::PluginLoader& loader_;
  ServiceHooks hooks_;
  bool lockstep_ = false;
  bool built_ = false;

  struct SourceSlot {
    loader::PluginPtr<Source> plugin;
    std::unique_ptr<SourceChannel> channel;
    bool required = true;
    int priority = 0;
    int cpu = -1;
    Thread thread;
  };
  std::vector<SourceSlot> sources_;
  std::vector<std::shared_ptr<SinkWorker>> sinks_;
  std::vector<Thread> sink_threads_;
  std::vector<SourceChannel*> source_channels_;
  std::vector<SinkChannel*> sink_channels_;
  // The estimators and their supervisor, swapped as a whole on reload. Ownership: the main
  // thread creates them and publishes them in pending_set_; the estimator thread moves them to
  // current_set_ and the old ones to retired_set_; the main thread deletes retired ones. So the
  // real-time thread never allocates or frees.
  struct LoadedEstimators {
    std::string primary_name, fallback_name;
    loader::PluginPtr<Estimator> primary;
    loader::PluginPtr<Estimator> fallback;
    // The supervisor drives the estimators through these, so their exceptions stay contained.
    std::unique_ptr<GuardedEstimator> primary_guard;
    std::unique_ptr<GuardedEstimator> fallback_guard;
    EstimatorSet set;  // the view of all the above the supervisor, stage and state keeper take
    std::unique_ptr<Supervisor> supervisor;
  };
  Status make_estimator_set(const config::EstimatorConfig& ec, std::unique_ptr<LoadedEstimators>& out);
  void take_pending_set(EstimatorStage& stage);
  void capture_state();
  void collect_retired_sets();
  std::atomic<LoadedEstimators*> current_set_{nullptr};
  std::atomic<LoadedEstimators*> pending_set_{nullptr};
  std::atomic<LoadedEstimators*> retired_set_{nullptr};
  std::atomic<std::uint64_t> swaps_{0};
  std::unique_ptr<StateKeeper> state_;  // the estimators' learnt state across restarts
  std::atomic<std::int64_t> last_cycle_ns_{0};  // CLOCK_MONOTONIC end of the latest cycle
  std::uint64_t diag_seen_ = 0;  // estimator thread: Diagnostics composed so far, handed on
  Diagnostics prev_diag_{};
  SiteInfo site_{};

  std::atomic<bool> stop_requested_{false};  // from a signal, the duration, or a fatal error
  std::atomic<bool> sources_stop_{false};    // tells source run() loops to return
  std::atomic<bool> estimator_stop_{false};
  std::atomic<bool> estimator_done_{false};
  std::atomic<bool> fatal_{false};
  Thread estimator_;

  // Estimator thread -> main thread: a copy of each Diagnostics, for logging and health.
  SpscRing<Diagnostics> diag_out_{8};
  Diagnostics last_diag_{};
  std::uint64_t logged_misses_ = 0;
  std::uint16_t logged_failovers_ = 0;
  // The published estimate's alignment: noted by the estimator thread, logged by the main one.
  void note_alignment(const NavState& nav);
  void log_alignment();
  std::atomic<std::uint64_t> alignment_note_{0};
  std::uint64_t logged_alignment_note_ = 0;
  bool first_nav_seen_ = false;        // estimator thread
  std::int64_t first_nav_t_ns_ = 0;    // estimator thread
  bool published_aligned_ = false;     // estimator thread
  std::uint8_t alignment_seq_ = 0;     // estimator thread
  std::string rt_warning_;
  bool memory_locked_ = false;
  std::atomic<bool> rt_report_ready_{false};
  std::vector<bool> source_reject_reported_;
  Diagnostics final_accounting_{};
  std::int64_t sink_stop_timeout_ns_ = 5'000'000'000;
  bool allow_unsafe_config_ = false;
  bool shut_down_ = false;
};

}  // namespace insd::core
