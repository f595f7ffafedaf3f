// The runtime's one UTC mapping (core/utc_mapping.hpp): a fix's UTC belongs to its epoch, the
// latency its source declares before its reception.
#include "insd/core/utc_mapping.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace insd::core {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kUtc = 1'750'000'000'000'000'000;  // 2025-06-15

GnssFix dated_fix(std::int64_t t_ns, std::int64_t latency_ns) {
  GnssFix f;
  f.t_ns = t_ns;
  f.utc_ns = kUtc;
  f.flags = kGnssHasUtcDate;
  f.latency_ns = latency_ns;
  return f;
}

NavState stamped(const UtcMapping& m, std::int64_t t_ns, bool wall_clock = false) {
  NavState nav;
  nav.t_ns = t_ns;
  m.stamp(nav, wall_clock);
  return nav;
}

TEST(UtcMapping, AFixsUtcIsItsEpochTheDeclaredLatencyBeforeItArrived) {
  UtcMapping m;
  m.observe(dated_fix(10'000 * kMs, 50 * kMs));  // its epoch was at 9.95 s
  const NavState nav = stamped(m, 10'020 * kMs);
  EXPECT_EQ(nav.utc_ns, kUtc + 70 * kMs);
  EXPECT_TRUE(nav.validity & kNavUtcFromGnss);
}

TEST(UtcMapping, AFixOfUnknownLatencyIsTakenAtItsReception) {
  UtcMapping m;
  m.observe(dated_fix(10'000 * kMs, -1));
  EXPECT_EQ(stamped(m, 10'020 * kMs).utc_ns, kUtc + 20 * kMs);
}

TEST(UtcMapping, TheLatestDatedFixIsTheReference) {
  UtcMapping m;
  m.observe(dated_fix(10'000 * kMs, 0));
  GnssFix later = dated_fix(11'000 * kMs, 0);
  later.utc_ns = kUtc + 1'000 * kMs + 3 * kMs;  // the receiver's clock moved 3 ms on
  m.observe(later);
  GnssFix undated = later;
  undated.t_ns = 12'000 * kMs;
  undated.utc_ns = 5;  // a time of day only: no mapping from it
  undated.flags = 0;
  m.observe(undated);
  EXPECT_EQ(stamped(m, 11'500 * kMs).utc_ns, kUtc + 1'503 * kMs);
}

TEST(UtcMapping, BeforeAnyFixTheWallClockInRealTimeAndNoneInLockstep) {
  const UtcMapping m;
  EXPECT_FALSE(m.from_gnss());
  NavState nav;
  nav.t_ns = 7;
  nav.utc_ns = 123;                  // whatever an estimator wrote is overwritten
  nav.validity = kNavUtcFromGnss;    // and its claim too
  m.stamp(nav, false);
  EXPECT_EQ(nav.utc_ns, 0);
  EXPECT_EQ(nav.validity & kNavUtcFromGnss, 0u);
  const std::int64_t now = monotonic_ns();
  const NavState live = stamped(m, now, true);
  EXPECT_LT(std::abs(live.utc_ns - realtime_ns()), 100 * kMs);
  EXPECT_EQ(live.validity & kNavUtcFromGnss, 0u);
}

}  // namespace
}  // namespace insd::core
