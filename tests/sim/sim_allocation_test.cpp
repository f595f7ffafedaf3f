// The sim allocates nothing per sample: a run's heap allocations do not grow with its length
// (counted by the test binary's operator new, counting_new.cpp).
#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "sim_fixture.hpp"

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
  const std::size_t before = testing::allocation_count();
  EXPECT_TRUE(sim.run(ctx).is_ok());
  pushed = ctx.pushed;
  return testing::allocation_count() - before;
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
