// Proves the real-time path allocates nothing: global operator new is replaced in this binary
// (plugins' calls resolve to it too), and counts calls made on the estimator thread once the
// hook has switched counting on after warm-up.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "insd/config/service_config.hpp"
#include "insd/core/service.hpp"

namespace {
thread_local bool t_counting = false;
std::atomic<std::uint64_t> g_rt_allocations{0};
}  // namespace

// These ARE the global allocation functions, so delete's free() matches new's malloc(); GCC
// cannot see that and warns (-Wmismatched-new-delete) on the replacements themselves.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t n) {
  if (t_counting) g_rt_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (t_counting) g_rt_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace insd;

namespace {

std::uint64_t rt_allocations_over_run(const std::string& toml, std::uint64_t* cycles_counted) {
  g_rt_allocations = 0;
  loader::PluginLoader loader;
  config::LoadResult cfg = config::parse_service_config(toml, "alloc.toml", loader);
  EXPECT_TRUE(cfg.config) << config::format_issues(cfg.issues);
  if (!cfg.config) return ~0ull;
  core::Service service(std::move(*cfg.config), loader);
  std::atomic<std::uint64_t> counted{0};
  core::ServiceHooks hooks;
  hooks.on_cycle = [&](std::uint64_t cycle) {
    if (cycle == 200) t_counting = true;  // after warm-up: alignment, first diagnostics
    if (t_counting) counted.fetch_add(1, std::memory_order_relaxed);
  };
  service.set_hooks(hooks);
  const Status built = service.build();
  EXPECT_TRUE(built.is_ok()) << built.message();
  if (!built) return ~0ull;
  EXPECT_TRUE(service.start().is_ok());
  EXPECT_EQ(service.run_until_stopped(0), 0);
  *cycles_counted = counted.load();
  return g_rt_allocations.load();
}

std::string config_with(const char* estimators, const char* sinks) {
  return std::string("[runtime]\nplugin_path = [\"") + TEST_PLUGIN_DIR + "\"]\nlock_memory = false\n" +
         "[[source]]\nplugin = \"test_imu\"\nsamples = 60000\nrate_hz = 200.0\n" + estimators + sinks;
}

}  // namespace

TEST(RealtimePath, TestEstimatorCyclesAllocateNothing) {
  std::uint64_t cycles = 0;
  const std::uint64_t allocs =
      rt_allocations_over_run(config_with("[estimator]\nprimary = \"test_gyro\"\n", ""), &cycles);
  EXPECT_GT(cycles, 2000u);
  EXPECT_EQ(allocs, 0u);
}

// The real estimators with the supervisor, and a real sink's ring: thousands of cycles, zero
// allocations on the estimator thread.
TEST(RealtimePath, RealEstimatorsAndSupervisorAllocateNothing) {
  std::uint64_t cycles = 0;
  const std::uint64_t allocs = rt_allocations_over_run(
      config_with("[estimator]\nprimary = \"ekf\"\nfallback = \"complementary\"\n",
                  "[[sink]]\nplugin = \"console\"\n"),
      &cycles);
  EXPECT_GT(cycles, 2000u);
  EXPECT_EQ(allocs, 0u);
}
