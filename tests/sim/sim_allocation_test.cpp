// The sim allocates nothing per sample: a run's heap allocations do not grow with its length
// (counted by the test binary's operator new, counting_new.cpp).
#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "multirotor_fixture.hpp"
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

std::size_t allocations_of_run(const std::string& options, std::size_t& pushed, bool multirotor = false) {
  SimSource sim;
  EXPECT_TRUE((multirotor ? testing::configure_uav(sim, options)
                          : testing::configure(sim, "speed = \"max\"\n" + options)).is_ok());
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

TEST(SimSource, MultirotorRunAllocatesNothingPerSample) {
  // config/sim-uav.toml: GNSS through NMEA, gusts, vibration, motor field; plus an outage.
  std::size_t short_pushed = 0, long_pushed = 0;
  const std::string outage = "gps_outages = [[0.5, 0.7], [10.0, 12.0]]\n";
  const std::size_t short_run = allocations_of_run(outage + "duration_s = 1.0\n", short_pushed, true);
  const std::size_t long_run = allocations_of_run(outage + "duration_s = 30.0\n", long_pushed, true);
  EXPECT_GT(long_pushed, 20 * short_pushed);
  EXPECT_EQ(long_run, short_run);
  EXPECT_GT(short_run, 0u);
}

}  // namespace
}  // namespace insd::sim
