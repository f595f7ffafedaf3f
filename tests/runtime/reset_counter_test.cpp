// NavState.reset_counter as the estimator stage publishes it: it steps once for a failover, once
// for the switch back, once for a new set of estimators (a reload) and once for each reset the
// active estimator reports itself, stays put on a steady run, and wraps at 256.
#include <gtest/gtest.h>

#include <atomic>

#include "insd/core/estimator_stage.hpp"

using namespace insd;
using namespace insd::core;

namespace {

// Healthy, at identity attitude, advancing with the IMU; `own_resets` is its own reset_counter.
class SteadyEstimator final : public Estimator {
 public:
  Status configure(const PluginConfig&) override { return Status::ok(); }
  void on_imu(const ImuSample& s) override { t_ns_ = s.t_ns; }
  void on_mag(const MagSample&) override {}
  void on_gnss(const GnssFix&) override {}
  void output(NavState& out) const override {
    out = NavState{};
    out.t_ns = t_ns_;
    out.health = 0;
    out.att_var_rad2 = {1e-4, 1e-4, 1e-3};
    out.reset_counter = own_resets;
  }
  void reinitialise(const NavState&) override { ++reinitialised; }
  std::uint8_t own_resets = 0;
  int reinitialised = 0;

 private:
  std::int64_t t_ns_ = 0;
};

struct Pipeline {
  std::atomic<bool> stop{false};
  SourceChannel imu{"imu", 0, 64, false, stop};
  SinkChannel out{"nav", 1024, kind_bit(RecordKind::kNav)};
  SourceChannel* sources[1] = {&imu};
  SinkChannel* sinks[1] = {&out};
  SteadyEstimator primary, fallback;
  Supervisor sup{EstimatorSet::unguarded(&primary, "primary", &fallback, "fallback"), SupervisorParams{}};
  EstimatorStage stage{sources, sinks, &sup, StageParams{}, stop};
  std::int64_t t_ns = 0;

  // One 100 Hz cycle; returns the published estimate.
  NavState cycle() {
    ImuSample s{};
    s.t_ns = t_ns += 10'000'000;
    imu.push(SensorRecord::of(s));
    stage.drain(t_ns);
    stage.publish(t_ns, DeadlineStats{});
    OutputRecord r;
    NavState last{};
    while (out.try_pop(r))
      if (r.kind == RecordKind::kNav) last = r.nav;
    return last;
  }
  // n cycles; returns the counter after them, and fails if it moved within them.
  std::uint8_t steady(int n) {
    const std::uint8_t first = cycle().reset_counter;
    for (int i = 1; i < n; ++i) EXPECT_EQ(cycle().reset_counter, first) << "cycle " << i;
    return first;
  }
};

}  // namespace

TEST(ResetCounter, SteadyRunKeepsItConstant) {
  Pipeline p;
  EXPECT_EQ(p.steady(1000), 0);
}

TEST(ResetCounter, AForcedFailoverAndTheSwitchBackEachStepIt) {
  Pipeline p;
  const std::uint8_t before = p.steady(100);
  p.sup.force_failover();
  const NavState switched = p.cycle();
  EXPECT_EQ(switched.active, 1);
  EXPECT_EQ(switched.reset_counter, static_cast<std::uint8_t>(before + 1));
  // On the fallback until the primary has been healthy for recovery_s (5 s), then back: one more.
  int cycles = 0;
  NavState n = p.cycle();
  while (n.active == 1 && cycles < 1000) {
    EXPECT_EQ(n.reset_counter, switched.reset_counter);
    n = p.cycle();
    ++cycles;
  }
  ASSERT_EQ(n.active, 0) << "never switched back";
  EXPECT_EQ(n.reset_counter, static_cast<std::uint8_t>(before + 2));
  EXPECT_EQ(p.steady(100), static_cast<std::uint8_t>(before + 2));
}

TEST(ResetCounter, TheActiveEstimatorsOwnResetStepsItAndTheInactiveOnesDoesNot) {
  Pipeline p;
  const std::uint8_t before = p.steady(10);
  p.fallback.own_resets = 7;  // not published: nothing to see
  EXPECT_EQ(p.steady(10), before);
  p.primary.own_resets = 1;
  EXPECT_EQ(p.steady(10), static_cast<std::uint8_t>(before + 1));
}

TEST(ResetCounter, ANewSetOfEstimatorsStepsIt) {
  Pipeline p;
  const std::uint8_t before = p.steady(10);
  SteadyEstimator primary2;
  Supervisor sup2(EstimatorSet::unguarded(&primary2, "primary2"), SupervisorParams{});
  p.stage.set_supervisor(&sup2);
  EXPECT_EQ(p.steady(10), static_cast<std::uint8_t>(before + 1));
}

// After a swap the new set publishes nothing until it has had an IMU sample: a cycle that drains
// none (its source thread starved) must not publish the new estimator's timeless estimate (t_ns 0:
// seen once under ThreadSanitizer, the reload test's output stepping back 18 h).
TEST(ResetCounter, ANewSetPublishesFromItsFirstImuSampleOn) {
  Pipeline p;
  p.steady(10);
  SteadyEstimator primary2;
  Supervisor sup2(EstimatorSet::unguarded(&primary2, "primary2"), SupervisorParams{});
  p.stage.set_supervisor(&sup2);
  p.stage.publish(p.t_ns + 10'000'000, DeadlineStats{});  // a cycle with nothing drained
  OutputRecord r;
  int navs = 0;
  while (p.out.try_pop(r))
    if (r.kind == RecordKind::kNav) ++navs;
  EXPECT_EQ(navs, 0);
  const NavState next = p.cycle();
  EXPECT_EQ(next.t_ns, p.t_ns);  // the new set's own time
}

TEST(ResetCounter, WrapsAt256) {
  Pipeline p;
  p.steady(2);
  for (int i = 1; i <= 256; ++i) {
    p.primary.own_resets = static_cast<std::uint8_t>(p.primary.own_resets + 1);
    EXPECT_EQ(p.cycle().reset_counter, static_cast<std::uint8_t>(i)) << i;
  }
  EXPECT_EQ(p.cycle().reset_counter, 0);
}
