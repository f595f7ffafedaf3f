// The sim allocates nothing per sample: a run's heap allocations do not grow with its length.
// This file replaces the global operator new of the test binary with a counting one.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "sim_fixture.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace insd::sim {
namespace {

// Counts records without storing them (storing would allocate in the test, not the sim).
class CountingContext final : public testing::CollectingContext {
 public:
  CountingContext() : CollectingContext(true) {}
  bool push(const SensorRecord&) override {
    ++pushed;
    return true;
  }
  std::size_t pushed = 0;
};

std::size_t allocations_of_run(const std::string& options, std::size_t& pushed) {
  SimSource sim;
  EXPECT_TRUE(testing::configure(sim, "speed = \"max\"\n" + options).is_ok());
  CountingContext ctx;
  const std::size_t before = g_allocations.load();
  EXPECT_TRUE(sim.run(ctx).is_ok());
  pushed = ctx.pushed;
  return g_allocations.load() - before;
}

TEST(SimSource, RunAllocatesNothingPerSample) {
  for (const char* gps : {"gps_via_nmea = false\n", "gps_via_nmea = true\n"}) {
    SCOPED_TRACE(gps);
    std::size_t short_pushed = 0, long_pushed = 0;
    const std::size_t short_run = allocations_of_run(std::string(gps) + "duration_s = 1.0\n", short_pushed);
    const std::size_t long_run = allocations_of_run(std::string(gps) + "duration_s = 30.0\n", long_pushed);
    EXPECT_GT(long_pushed, 20 * short_pushed);
    EXPECT_EQ(long_run, short_run);
    EXPECT_GT(short_run, 0u);  // the counter is live: setting up a run does allocate (seed_seq)
  }
}

}  // namespace
}  // namespace insd::sim
