#include "insd/calibrate/live_recorder.hpp"

#include <csignal>
#include <ctime>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <thread>

#include "insd/config/issue.hpp"
#include "insd/config/service_config.hpp"
#include "insd/core/service.hpp"
#include "insd/loader/plugin_loader.hpp"

namespace insd::calibrate {
namespace {

// Runs on the runtime's sink thread (never the real-time estimator thread), so a mutex is fine.
class RecordingSink final : public Sink {
 public:
  explicit RecordingSink(Recording& r, std::mutex& m) : rec_(r), mutex_(m) {}
  Status configure(const PluginConfig&) override { return Status::ok(); }
  std::uint32_t wanted_kinds() const override {
    return kind_bit(RecordKind::kImu) | kind_bit(RecordKind::kMag) | kind_bit(RecordKind::kTruth);
  }
  Status start() override { return Status::ok(); }
  void consume(const OutputRecord& r) override {
    const std::lock_guard lock(mutex_);
    switch (r.kind) {
      case RecordKind::kImu: rec_.imu.push_back(r.imu); break;
      case RecordKind::kMag: rec_.mag.push_back(r.mag); break;
      case RecordKind::kTruth: rec_.truth.push_back(r.truth); break;
      default: break;
    }
  }

 private:
  Recording& rec_;
  std::mutex& mutex_;
};

}  // namespace

bool record_live(const LiveOptions& options, Recording& out, std::string& error) {
  loader::PluginLoader loader;
  config::LoadResult loaded = config::load_service_config(options.config_path, loader);
  if (!loaded.config) {
    error = config::format_issues(loaded.issues);
    return false;
  }
  config::ServiceConfig cfg = std::move(*loaded.config);
  if (options.source_index >= cfg.sources.size()) {
    error = options.config_path + ": has " + std::to_string(cfg.sources.size()) +
            " [[source]] tables; --source " + std::to_string(options.source_index) + " does not exist";
    return false;
  }
  config::SourceConfig source = cfg.sources[options.source_index];
  source.calibration = {};  // raw data: identity calibration ...
  source.mounting_deg = {0.0, 0.0, 0.0};  // ... in the chip's own axes
  source.required = true;
  cfg.sources = {source};
  cfg.sinks.clear();
  cfg.estimator = {};  // primary "" = no estimator
  cfg.runtime.lock_memory = false;

  // Ctrl-C (or SIGTERM) ends the recording, and the fit goes on with what was recorded. The
  // Service takes no signals (it is a library class): this tool blocks them before its threads
  // start, so they inherit the mask, and takes them on this thread between the service's ticks.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigset_t previous_mask;
  pthread_sigmask(SIG_BLOCK, &stop_signals, &previous_mask);
  struct RestoreMask {
    const sigset_t& mask;
    ~RestoreMask() { pthread_sigmask(SIG_SETMASK, &mask, nullptr); }
  } restore_mask{previous_mask};

  std::mutex mutex;
  core::Service service(std::move(cfg), loader);
  service.add_sink("insd-calibrate", std::make_unique<RecordingSink>(out, mutex), 1u << 16);
  core::ServiceHooks hooks;
  hooks.wait = [&service, &stop_signals](std::int64_t max_ns) {
    const timespec wait{static_cast<time_t>(max_ns / 1'000'000'000), static_cast<long>(max_ns % 1'000'000'000)};
    if (sigtimedwait(&stop_signals, nullptr, &wait) > 0) service.request_stop();
  };
  service.set_hooks(std::move(hooks));
  if (Status st = service.build(); !st) {
    error = st.message();
    return false;
  }
  if (Status st = service.start(); !st) {
    error = st.message();
    return false;
  }

  std::atomic<bool> done{false};
  std::thread progress;
  if (options.on_progress) {
    progress = std::thread([&] {
      while (!done.load()) {
        for (int i = 0; i < 10 && !done.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (done.load()) break;
        const std::lock_guard lock(mutex);
        if (options.on_progress(out)) service.request_stop();
      }
    });
  }
  const int code = service.run_until_stopped(options.duration_s);
  done.store(true);
  if (progress.joinable()) progress.join();
  if (code != 0) {
    error = "the source stopped with an error (exit code " + std::to_string(code) + "); see the log above";
    return false;
  }
  return true;
}

}  // namespace insd::calibrate
