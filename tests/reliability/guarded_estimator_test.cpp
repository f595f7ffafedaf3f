// An estimator's exceptions are contained and make it unhealthy until re-initialised.
#include "insd/core/guarded_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace insd;

namespace {

class Thrower final : public Estimator {
 public:
  Status configure(const PluginConfig&) override { return Status::ok(); }
  void on_imu(const ImuSample&) override {
    ++imu_calls;
    if (throw_on_imu) throw std::runtime_error("singular matrix");
  }
  void on_mag(const MagSample&) override {}
  void on_gnss(const GnssFix&) override {}
  void output(NavState& out) const override { out = NavState{}; out.health = 0; }
  void reinitialise(const NavState&) override {}
  bool throw_on_imu = false;
  int imu_calls = 0;
};

bool finite_attitude(const NavState& s) { return std::isfinite(s.q_nb[0]) && std::isfinite(s.euler_rad[2]); }

}  // namespace

TEST(GuardedEstimator, AnExceptionMakesTheOutputNonFiniteAndIsCounted) {
  Thrower inner;
  core::GuardedEstimator g(inner, "thrower");
  NavState out;
  g.on_imu(ImuSample{});
  g.output(out);
  EXPECT_TRUE(finite_attitude(out));
  inner.throw_on_imu = true;
  ImuSample s;
  s.t_ns = 42;
  g.on_imu(s);
  g.output(out);
  EXPECT_FALSE(finite_attitude(out));
  EXPECT_TRUE(out.health & kHealthNumericalFault);
  EXPECT_EQ(out.t_ns, 42);
  EXPECT_EQ(g.faults(), 1u);
  // Unhealthy: fed nothing more, so it cannot throw again until re-initialised.
  g.on_imu(s);
  EXPECT_EQ(inner.imu_calls, 2);
  EXPECT_EQ(g.faults(), 1u);
}

TEST(GuardedEstimator, TheFirstFaultIsReportedOnceWithWhereAndWhat) {
  Thrower inner;
  inner.throw_on_imu = true;
  core::GuardedEstimator g(inner, "thrower");
  EXPECT_EQ(g.take_first_report(), "");
  g.on_imu(ImuSample{});
  const std::string report = g.take_first_report();
  EXPECT_NE(report.find("on_imu"), std::string::npos) << report;
  EXPECT_NE(report.find("singular matrix"), std::string::npos) << report;
  EXPECT_EQ(g.take_first_report(), "");
}

TEST(GuardedEstimator, ReinitialiseGivesItAnotherChance) {
  Thrower inner;
  inner.throw_on_imu = true;
  core::GuardedEstimator g(inner, "thrower");
  g.on_imu(ImuSample{});
  inner.throw_on_imu = false;
  g.reinitialise(NavState{});
  g.on_imu(ImuSample{});
  NavState out;
  g.output(out);
  EXPECT_TRUE(finite_attitude(out));
  EXPECT_EQ(inner.imu_calls, 2);
}
