#include "insd/core/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

using namespace insd;
using namespace insd::core;
using insd::navmath::deg_to_rad;

namespace {

// An estimator whose output the test dictates: each cycle it reports `state`, advanced in time.
class ScriptedEstimator final : public Estimator {
 public:
  Status configure(const PluginConfig&) override { return Status::ok(); }
  void on_imu(const ImuSample& s) override { state.t_ns = s.t_ns; }
  void on_mag(const MagSample&) override {}
  void on_gnss(const GnssFix&) override {}
  void on_baro(const BaroSample& s) override { last_pressure_pa = s.pressure_pa; }
  void output(NavState& out) const override { out = state; }
  void reinitialise(const NavState& from) override {
    ++reinitialised;
    state.q_nb = from.q_nb;
    state.euler_rad = from.euler_rad;
    state.att_var_rad2 = from.att_var_rad2;
    if (heal_on_reinit) broken = false;
  }
  NavState state = healthy_state();
  bool broken = false;
  bool heal_on_reinit = true;
  int reinitialised = 0;
  double last_pressure_pa = kNaN;

  static NavState healthy_state() {
    NavState s{};
    s.health = 0;
    s.att_var_rad2 = {1e-4, 1e-4, 1e-3};
    return s;
  }
};

void set_yaw(NavState& s, double yaw_rad) {
  s.q_nb = navmath::to_array(navmath::quat_from_euler(0, 0, yaw_rad));
  s.euler_rad = {0, 0, yaw_rad};
}

struct Rig {
  ScriptedEstimator primary, fallback;
  SupervisorParams params;
  Supervisor sup{EstimatorSet::unguarded(&primary, "primary", &fallback, "fallback"), params};
  std::int64_t t_ns = 0;
  // Runs n cycles of 10 ms; `mutate` may spoil the primary's state before each output.
  template <class F>
  NavState run(int n, F&& mutate) {
    NavState out{};
    for (int i = 0; i < n; ++i) {
      t_ns += 10'000'000;
      ImuSample s{};
      s.t_ns = t_ns;
      sup.on_imu(s);
      mutate(primary.state);
      sup.output(out);
    }
    return out;
  }
  NavState run(int n) {
    return run(n, [](NavState&) {});
  }
};

}  // namespace

TEST(Supervisor, ForwardsBarometerReadingsToBothEstimators) {
  Rig r;
  BaroSample b;
  b.pressure_pa = 100653.27;
  r.sup.on_baro(b);
  EXPECT_EQ(r.primary.last_pressure_pa, 100653.27);
  EXPECT_EQ(r.fallback.last_pressure_pa, 100653.27);
}

TEST(Supervisor, PublishesThePrimaryWhileHealthy) {
  Rig rig;
  const NavState out = rig.run(100);
  EXPECT_EQ(out.active, 0);
  EXPECT_EQ(out.failovers, 0);
  EXPECT_STREQ(out.estimator, "primary");
}

TEST(Supervisor, NanInjectionSwitchesToTheFallback) {
  Rig rig;
  rig.run(10);
  NavState out = rig.run(1, [](NavState& s) { s.q_nb[1] = std::nan(""); });
  EXPECT_EQ(out.active, 1);
  EXPECT_EQ(out.failover_reason, static_cast<int>(FailoverReason::kNonFinite));
  EXPECT_STREQ(out.estimator, "fallback");
  EXPECT_EQ(rig.primary.reinitialised, 1);
  EXPECT_TRUE(std::isfinite(out.q_nb[0]));
}

TEST(Supervisor, CovarianceBlowUpSwitches) {
  Rig rig;
  rig.run(10);
  const NavState out = rig.run(1, [](NavState& s) { s.att_var_rad2[2] = 50.0; });
  EXPECT_EQ(out.active, 1);
  EXPECT_EQ(out.failover_reason, static_cast<int>(FailoverReason::kCovariance));
}

TEST(Supervisor, NegativeVarianceSwitches) {
  Rig rig;
  const NavState out = rig.run(1, [](NavState& s) { s.att_var_rad2[0] = -1e-6; });
  EXPECT_EQ(out.failover_reason, static_cast<int>(FailoverReason::kCovariance));
}

TEST(Supervisor, DivergenceFromTheFallbackSwitchesAfterTheConfiguredTime) {
  Rig rig;
  // The primary drifts away in yaw at 20 deg/s; the fallback stays at 0.
  double yaw = 0.0;
  NavState out{};
  int cycles = 0;
  while (out.active == 0 && cycles < 1000) {
    out = rig.run(1, [&](NavState& s) {
      yaw += deg_to_rad(0.2);
      set_yaw(s, yaw);
    });
    ++cycles;
  }
  ASSERT_EQ(out.active, 1);
  EXPECT_EQ(out.failover_reason, static_cast<int>(FailoverReason::kDisagreement));
  // 15 deg is reached after 75 cycles, then 2 s (200 cycles) of disagreement.
  EXPECT_NEAR(cycles, 75 + 200, 3);
}

// Cycles until the primary, turned away from the fallback by `step` each cycle while it reports
// `health`, is taken out (at most 1000).
int cycles_to_failover(Rig& rig, const Eigen::Quaterniond& step, std::uint32_t health) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  NavState out{};
  int cycles = 0;
  while (out.active == 0 && cycles < 1000) {
    out = rig.run(1, [&](NavState& s) {
      q = (q * step).normalized();
      s.q_nb = navmath::to_array(q);
      s.health = health;
    });
    ++cycles;
  }
  return cycles;
}

const Eigen::Quaterniond kYawStep(Eigen::AngleAxisd(deg_to_rad(0.2), Eigen::Vector3d::UnitZ()));
const Eigen::Quaterniond kRollStep(Eigen::AngleAxisd(deg_to_rad(0.2), Eigen::Vector3d::UnitX()));

TEST(Supervisor, APrimaryThatNeverTookTheFieldIsJudgedByItsTiltNotItsHeading) {
  // The fallback's heading is the magnetometer's; a primary that has refused that field as
  // disturbed since it started holds another heading and is not failing for it.
  Rig heading_away;
  heading_away.run(10);  // 0.1 s with no flag yet: an estimator before its first field update
  EXPECT_EQ(cycles_to_failover(heading_away, kYawStep, kHealthMagDisturbed), 1000);
  EXPECT_EQ(heading_away.sup.failovers(), 0u);
  Rig tilting_away;  // its tilt is still compared: 15 deg after 75 cycles, then 2 s
  EXPECT_NEAR(cycles_to_failover(tilting_away, kRollStep, kHealthMagDisturbed), 75 + 200, 3);
}

TEST(Supervisor, APrimaryThatTookTheFieldAndThenRefusesItIsJudgedWhole) {
  // A faulty gyro moves the primary's tilt, so the field's dip, and raises the same flag.
  Rig rig;
  rig.run(250);  // healthy for 2.5 s, the field seen and not flagged
  EXPECT_NEAR(cycles_to_failover(rig, kYawStep, kHealthMagDisturbed), 75 + 200, 3);
  EXPECT_EQ(rig.sup.last_reason(), FailoverReason::kDisagreement);
}

TEST(Supervisor, PublishedAttitudeIsContinuousAcrossTheSwitch) {
  Rig rig;
  set_yaw(rig.primary.state, deg_to_rad(10));  // the primary is 10 deg off the fallback...
  NavState before = rig.run(50);
  const Eigen::Quaterniond q_before = navmath::to_eigen(before.q_nb);
  rig.sup.force_failover();  // ...and is dropped
  NavState after = rig.run(1);
  EXPECT_EQ(after.active, 1);
  // One cycle later the output is still within a cycle's share of the 10 deg jump.
  EXPECT_LT(navmath::rad_to_deg(navmath::angle_between(q_before, navmath::to_eigen(after.q_nb))), 0.2);
  // After the blend (1 s) it is the fallback's own attitude.
  after = rig.run(120);
  EXPECT_LT(navmath::angle_between(navmath::to_eigen(after.q_nb), navmath::to_eigen(rig.fallback.state.q_nb)), 1e-9);
}

TEST(Supervisor, TheLocalPositionStaysThePrimarysAndContinuousThroughAFailover) {
  Rig rig;
  rig.fallback.state.odom_ned_m = kNaN3;  // the complementary keeps no local position
  double x = 0.0;
  const auto drive = [&x](NavState& s) {
    x += 0.005;  // 0.5 m/s
    s.odom_ned_m = {x, 0.0, 0.0};
  };
  NavState out = rig.run(50, drive);
  EXPECT_DOUBLE_EQ(out.odom_ned_m[0], x);
  rig.sup.force_failover();
  out = rig.run(1, drive);
  ASSERT_EQ(out.active, 1);
  EXPECT_DOUBLE_EQ(out.odom_ned_m[0], x);  // not NaN, not back at a fallback's own
  out = rig.run(static_cast<int>(rig.params.recovery_s * 100) + 10, drive);
  EXPECT_EQ(out.active, 0);
  EXPECT_DOUBLE_EQ(out.odom_ned_m[0], x);
}

TEST(Supervisor, PrimaryTakesOverAgainAfterTheRecoveryPeriod) {
  Rig rig;
  rig.run(10);
  rig.sup.force_failover();
  NavState out = rig.run(1);
  ASSERT_EQ(out.active, 1);
  out = rig.run(static_cast<int>(rig.params.recovery_s * 100) - 5);
  EXPECT_EQ(out.active, 1);  // not yet
  out = rig.run(10);
  EXPECT_EQ(out.active, 0);
  EXPECT_EQ(out.failover_reason, static_cast<int>(FailoverReason::kRecovered));
  EXPECT_EQ(out.failovers, 2);
}

TEST(Supervisor, ASickPrimaryStaysOutAndIsRestartedFromTheFallback) {
  Rig rig;
  rig.primary.heal_on_reinit = false;
  NavState out = rig.run(600, [](NavState& s) { s.att_var_rad2[1] = 10.0; });
  EXPECT_EQ(out.active, 1);
  EXPECT_EQ(out.failovers, 1);
  EXPECT_GT(rig.primary.reinitialised, 100);
}

TEST(Supervisor, WithoutAFallbackThePrimaryIsAlwaysPublished) {
  ScriptedEstimator primary;
  Supervisor sup(EstimatorSet::unguarded(&primary, "primary"), SupervisorParams{});
  primary.state.q_nb[2] = std::nan("");
  NavState out{};
  sup.output(out);
  EXPECT_EQ(out.active, 0);
  EXPECT_STREQ(out.estimator, "primary");
}

TEST(Supervisor, NumericalFaultReportedByTheEstimatorSwitchesAsNonFinite) {
  Rig rig;
  rig.run(10);
  // Finite output, but the estimator says it caught a non-finite state and re-aligned.
  const NavState out = rig.run(1, [](NavState& s) { s.health |= kHealthNumericalFault; });
  EXPECT_EQ(out.active, 1);
  EXPECT_EQ(out.failover_reason, static_cast<int>(FailoverReason::kNonFinite));
}

TEST(Supervisor, APrimaryThatDriftsAwayAgainWhileOutIsRestartedFromTheFallback) {
  Rig rig;
  rig.sup.force_failover();
  rig.run(1);
  ASSERT_EQ(rig.primary.reinitialised, 1);
  // Out, the primary drifts off in yaw at 20 deg/s from wherever it was restarted.
  NavState out = rig.run(400, [](NavState& s) {
    const double yaw = navmath::euler_from_quat(navmath::to_eigen(s.q_nb)).z();
    set_yaw(s, yaw + deg_to_rad(0.2));
  });
  EXPECT_EQ(out.active, 1);
  EXPECT_GE(rig.primary.reinitialised, 2);  // restarted on the disagreement, not left to wander
  EXPECT_EQ(out.failovers, 1);
}

TEST(Supervisor, AVariancePinnedAtTheLimitSwitches) {
  Rig rig;
  rig.run(10);
  // A filter that bounds its covariance holds a blown-up variance exactly at its bound.
  const NavState out = rig.run(1, [&](NavState& s) { s.att_var_rad2[0] = rig.params.variance_limit_rad2; });
  EXPECT_EQ(out.failover_reason, static_cast<int>(FailoverReason::kCovariance));
}

TEST(Supervisor, HeadingVarianceMayGrowWhileNoMagnetometerObservesHeading) {
  Rig rig;
  const NavState out = rig.run(100, [](NavState& s) {
    s.health |= kHealthNoMag;
    s.att_var_rad2[2] = 9.0;
  });
  EXPECT_EQ(out.active, 0);
  EXPECT_EQ(out.failovers, 0);
}
