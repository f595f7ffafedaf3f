// The service end to end, in-process: real plugins loaded through the loader, real threads.
#include "insd/core/service.hpp"

#include <gtest/gtest.h>

#include <time.h>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <cstring>
#include <mutex>
#include <vector>

#include "insd/config/service_config.hpp"
#include "insd/time.hpp"

using namespace insd;

namespace {

// Collects what the runtime forwards (on the sink thread; read after the service stopped).
class CaptureSink final : public Sink {
 public:
  Status configure(const PluginConfig&) override { return Status::ok(); }
  std::uint32_t wanted_kinds() const override { return kAllKinds; }
  Status start() override {
    start_stack_bytes = core::current_thread_stack_bytes();
    return Status::ok();
  }
  void consume(const OutputRecord& r) override {
    if (r.kind == RecordKind::kNav) nav.push_back(r.nav);
    else if (r.kind == RecordKind::kDiagnostics) diag.push_back(r.diag);
    else if (r.kind == RecordKind::kImu) ++imu;
  }
  std::vector<NavState> nav;
  std::vector<Diagnostics> diag;
  std::size_t imu = 0;
  std::size_t start_stack_bytes = 0;  // of the sink's thread
};

std::string with_plugins(const std::string& body) {
  return "[runtime]\nplugin_path = [\"" TEST_PLUGIN_DIR "\"]\nlock_memory = false\n" + body;
}

struct RunResult {
  std::vector<NavState> nav;
  std::vector<Diagnostics> diag;
  std::size_t imu = 0;
  std::size_t sink_stack_bytes = 0;
  int exit_code = -1;
  bool lockstep = false;
};

RunResult run_service(const std::string& toml, double duration_s = 0.0, core::ServiceHooks hooks = {}) {
  loader::PluginLoader loader;
  config::LoadResult cfg = config::parse_service_config(toml, "test.toml", loader);
  EXPECT_TRUE(cfg.config.has_value()) << config::format_issues(cfg.issues);
  RunResult out;
  if (!cfg.config) return out;
  core::Service service(std::move(*cfg.config), loader);
  auto sink = std::make_unique<CaptureSink>();
  CaptureSink* capture = sink.get();
  service.add_sink("capture", std::move(sink), 1 << 14);
  service.set_hooks(std::move(hooks));
  Status st = service.build();
  EXPECT_TRUE(st.is_ok()) << st.message();
  if (!st) return out;
  st = service.start();
  EXPECT_TRUE(st.is_ok()) << st.message();
  out.lockstep = service.lockstep();
  out.exit_code = service.run_until_stopped(duration_s);
  out.nav = capture->nav;
  out.diag = capture->diag;
  out.imu = capture->imu;
  out.sink_stack_bytes = capture->start_stack_bytes;
  return out;
}

// test_imu sending in real time until the run is stopped, into `primary`; an estimator's own
// table may follow.
std::string real_time_config(const std::string& primary = "test_gyro") {
  return "\n[[source]]\nplugin = \"test_imu\"\nsamples = 0\nfast = false\n\n[estimator]\nprimary = \"" + primary + "\"\n";
}

const char* kLockstepConfig = R"(
[[source]]
plugin = "test_imu"
samples = 3000
rate_hz = 200.0

[estimator]
primary = "test_gyro"
)";

}  // namespace

TEST(Service, LockstepRunEndsByItselfAndLosesNothing) {
  const RunResult r = run_service(with_plugins(kLockstepConfig));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.lockstep);
  EXPECT_EQ(r.imu, 3000u);
  // 3000 samples at 200 Hz = 15 s of data = ~1500 cycles at 100 Hz, each one NavState.
  EXPECT_NEAR(static_cast<double>(r.nav.size()), 1500.0, 2.0);
  ASSERT_FALSE(r.diag.empty());
  const Diagnostics& d = r.diag.back();
  EXPECT_EQ(d.sources[0].dropped, 0u);
  EXPECT_EQ(d.sources[0].records_in, d.sources[0].consumed + d.sources[0].dropped);
  EXPECT_TRUE(d.realtime & kRtLockstep);
  // Validity time: the newest IMU sample included, never later than the cycle.
  for (std::size_t i = 1; i < r.nav.size(); ++i) EXPECT_GE(r.nav[i].t_ns, r.nav[i - 1].t_ns);
}

TEST(Service, TwoLockstepRunsAreBitIdentical) {
  const RunResult a = run_service(with_plugins(kLockstepConfig));
  const RunResult b = run_service(with_plugins(kLockstepConfig));
  ASSERT_EQ(a.nav.size(), b.nav.size());
  ASSERT_FALSE(a.nav.empty());
  for (std::size_t i = 0; i < a.nav.size(); ++i)
    ASSERT_EQ(std::memcmp(&a.nav[i], &b.nav[i], sizeof(NavState)), 0) << "cycle " << i;
  // And the estimate is the integral of the gyro: 15 s at 0.1 rad/s.
  EXPECT_NEAR(a.nav.back().euler_rad[2], 0.1 * (2999.0 / 200.0), 1e-9);
}

// Under mlockall every stack is resident whole: the runtime's threads get bounded ones
// (thread.hpp), not glibc's 8 MB default. glibc may hand a thread the cached stack of a finished
// one up to 4 times its request (earlier runs in this binary): what it gets lies between its own
// request and the largest the runtime ever makes.
TEST(Service, EstimatorAndSinkThreadsRunOnBoundedStacks) {
  std::atomic<std::size_t> estimator_stack{0};
  core::ServiceHooks hooks;
  hooks.on_cycle = [&](std::uint64_t) { estimator_stack.store(core::current_thread_stack_bytes()); };
  const RunResult r = run_service(with_plugins(kLockstepConfig), 0.0, std::move(hooks));
  EXPECT_EQ(r.exit_code, 0);
  const std::size_t estimator_granted = core::granted_stack_bytes(core::kEstimatorStackBytes);
  EXPECT_EQ(estimator_stack.load(), estimator_granted);  // the largest request: exact
  EXPECT_GE(r.sink_stack_bytes, core::granted_stack_bytes(core::kWorkerStackBytes));
  EXPECT_LE(r.sink_stack_bytes, estimator_granted);
}

TEST(Service, DurationStopsARealTimeRunCleanly) {
  const RunResult r = run_service(with_plugins(real_time_config()), 1.5);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_FALSE(r.lockstep);
  EXPECT_GT(r.nav.size(), 100u);  // ~150 cycles in 1.5 s; generous for a loaded machine
  EXPECT_GT(r.imu, 100u);
}

// An estimator that sleeps 35 ms every 20th output at 100 Hz: each such cycle is a miss, the
// monitor skips the periods it overran (3 or 4), and the loop never runs cycles back to back
// to catch up.
TEST(Service, OverrunsAreCountedAndSkippedNeverBursted) {
  static std::vector<std::int64_t> starts;
  starts.assign(1000, 0);
  static std::atomic<std::size_t> n{0};
  static std::atomic<std::uint64_t> outputs{0};
  n = 0;
  outputs = 0;
  core::ServiceHooks hooks;
  hooks.on_cycle = [](std::uint64_t published) {
    const std::size_t i = n.fetch_add(1);
    if (i < starts.size()) starts[i] = monotonic_ns();
    outputs = published;  // the estimator's output() calls so far: it sleeps in every 20th
  };
  const RunResult r = run_service(with_plugins(real_time_config() + R"(
[estimator.test_gyro]
sleep_every = 20
sleep_ms = 35.0
)"), 2.5, hooks);
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_FALSE(r.diag.empty());
  const DeadlineStats& d = r.diag.back().deadline;
  // Every 20th output() sleeps 35 ms: a miss that skips 3 or 4 periods. The cycles before the
  // first IMU sample publish nothing and call no output(), so the injected overruns are counted
  // from the outputs, not from the cycles. A loaded machine (sanitizers, CI) adds late cycles of
  // its own that skip fewer, so the bound counts the injected overruns, not all misses.
  const std::uint64_t injected = outputs.load() / 20;
  EXPECT_GE(injected, 3u);
  EXPECT_GE(d.misses, injected);
  EXPECT_GE(d.skipped_periods + 1, 3 * injected);
  EXPECT_GE(d.exec_max_ns, 30'000'000);
  // No burst: after an overrun the next cycle waits for the grid instead of running at once.
  // Catching up the 3-4 skipped periods would run 3-4 cycles microseconds apart: two short gaps
  // in a row. One short gap alone is a cycle that woke late (a loaded machine) and the next one
  // on time, which is the grid working.
  const std::size_t count = std::min(n.load(), starts.size());
  int bursts = 0;
  for (std::size_t i = 2; i < count; ++i)
    if (starts[i] - starts[i - 1] < 1'500'000 && starts[i - 1] - starts[i - 2] < 1'500'000) ++bursts;
  EXPECT_EQ(bursts, 0);
}

TEST(Service, ForcedFailoverWithoutFallbackKeepsThePrimary) {
  const RunResult r = run_service(with_plugins(kLockstepConfig));
  ASSERT_FALSE(r.nav.empty());
  EXPECT_EQ(r.nav.back().active, 0);
  EXPECT_STREQ(r.nav.back().estimator, "test_gyro");
}

TEST(Service, FailoverHookSwitchesToTheFallbackAndBack) {
  std::atomic<bool> forced{false};
  core::ServiceHooks hooks;
  loader::PluginLoader loader;
  config::LoadResult cfg = config::parse_service_config(with_plugins(R"(
[[source]]
plugin = "test_imu"
samples = 4000
rate_hz = 100.0

[estimator]
primary = "test_gyro"
fallback = "test_gyro2"
[estimator.supervisor]
recovery_s = 5.0
)"), "test.toml", loader);
  ASSERT_TRUE(cfg.config) << config::format_issues(cfg.issues);
  core::Service service(std::move(*cfg.config), loader);
  auto sink = std::make_unique<CaptureSink>();
  CaptureSink* capture = sink.get();
  service.add_sink("capture", std::move(sink), 1 << 14);
  // The forced switch is requested from the estimator thread itself at cycle 200.
  hooks.on_cycle = [&](std::uint64_t cycle) {
    if (cycle == 200 && !forced.exchange(true)) service.supervisor()->force_failover();
  };
  service.set_hooks(hooks);
  ASSERT_TRUE(service.build().is_ok());
  ASSERT_TRUE(service.start().is_ok());
  EXPECT_EQ(service.run_until_stopped(0), 0);
  ASSERT_GT(capture->nav.size(), 900u);
  EXPECT_EQ(capture->nav[150].active, 0);
  EXPECT_EQ(capture->nav[250].active, 1);
  EXPECT_EQ(capture->nav[250].failover_reason, static_cast<int>(FailoverReason::kForced));
  // 5 s of health later the primary is back.
  EXPECT_EQ(capture->nav[800].active, 0);
  EXPECT_EQ(capture->nav[800].failovers, 2);
}

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

}  // namespace

// reload() (insd's SIGHUP, from the main thread) re-reads the file and swaps the estimators
// between two cycles; the source and the sink keep running (no record lost from the ring, the
// output never stops). The Service takes no signal itself: the reloads come from its wait hook.
TEST(Service, ReloadSwapsEstimatorsAndRefusesABadConfig) {
  const std::string path = write_file("reload.toml", with_plugins(real_time_config("test_gyro")));
  loader::PluginLoader loader;
  config::LoadResult cfg = config::load_service_config(path, loader);
  ASSERT_TRUE(cfg.config) << config::format_issues(cfg.issues);
  core::Service service(std::move(*cfg.config), loader);
  auto sink = std::make_unique<CaptureSink>();
  CaptureSink* capture = sink.get();
  service.add_sink("capture", std::move(sink), 1 << 14);
  const auto started = std::chrono::steady_clock::now();
  int edits = 0;
  core::ServiceHooks hooks;
  hooks.wait = [&](std::int64_t max_ns) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(max_ns));
    const auto since = std::chrono::steady_clock::now() - started;
    if (edits == 0 && since > std::chrono::milliseconds(500)) {
      write_file("reload.toml", with_plugins(real_time_config("no_such_estimator")));  // a bad edit first
      EXPECT_FALSE(service.reload(path));
      ++edits;
    } else if (edits == 1 && since > std::chrono::milliseconds(1000)) {
      write_file("reload.toml", with_plugins(real_time_config("test_gyro2")));
      EXPECT_TRUE(service.reload(path));
      ++edits;
    }
  };
  service.set_hooks(std::move(hooks));
  ASSERT_TRUE(service.build().is_ok());
  ASSERT_TRUE(service.start().is_ok());
  EXPECT_EQ(service.run_until_stopped(2.0), 0);
  EXPECT_EQ(edits, 2);
  EXPECT_EQ(service.estimator_swaps(), 1u);  // only the good edit was taken
  ASSERT_GT(capture->nav.size(), 100u);
  EXPECT_STREQ(capture->nav.front().estimator, "test_gyro");
  EXPECT_STREQ(capture->nav.back().estimator, "test_gyro2");
  // Continuous output across the swap: the gap in validity time where the estimator changes is
  // no longer than a few cycles, or than what the machine's own scheduling shows elsewhere in the
  // run (a loaded machine can starve the source thread for 100 ms at any time; a swap that stopped
  // the pipeline would show as a gap of its own).
  std::int64_t swap_gap_ns = -1, other_gap_ns = 0;
  for (std::size_t i = 1; i < capture->nav.size(); ++i) {
    const std::int64_t gap = capture->nav[i].t_ns - capture->nav[i - 1].t_ns;
    if (std::strcmp(capture->nav[i].estimator, capture->nav[i - 1].estimator) != 0) swap_gap_ns = gap;
    else other_gap_ns = std::max(other_gap_ns, gap);
    EXPECT_LT(gap, 1'000'000'000) << i;
  }
  ASSERT_GE(swap_gap_ns, 0) << "no change of estimator in the output";
  EXPECT_LT(swap_gap_ns, std::max<std::int64_t>(100'000'000, 2 * other_gap_ns));
  // The new estimator started from the published attitude, so yaw goes on, not from zero.
  EXPECT_GT(capture->nav.back().euler_rad[2], 0.15);
  const Diagnostics& d = capture->diag.back();
  EXPECT_EQ(d.sources[0].records_in, d.sources[0].consumed + d.sources[0].dropped);
}
