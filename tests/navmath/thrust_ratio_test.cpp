// The thrust ratio both motor-field models read (navmath/thrust_ratio.hpp).
#include "insd/navmath/thrust_ratio.hpp"

#include <cmath>
#include <algorithm>
#include <limits>

#include <gtest/gtest.h>

namespace {

using insd::navmath::ThrustRatio;

constexpr double kG = 9.81;
constexpr double kTau_s = 0.1;

TEST(ThrustRatio, PrimesOnTheFirstSampleSoHoverReadsOneAtOnce) {
  ThrustRatio t;
  EXPECT_FALSE(t.primed());
  t.update(-kG, kG, 0.005, kTau_s);
  EXPECT_TRUE(t.primed());
  EXPECT_DOUBLE_EQ(t.value(), 1.0);
}

TEST(ThrustRatio, FollowsAStepWithTheFirstOrderLag) {
  ThrustRatio t;
  t.update(0.0, kG, 0.005, kTau_s);  // primed at zero thrust
  // One time constant after a step to hover: 1 - 1/e within the discretisation's share.
  for (int i = 0; i < 20; ++i) t.update(-kG, kG, 0.005, kTau_s);
  EXPECT_NEAR(t.value(), 1.0 - std::exp(-1.0), 0.01);
  for (int i = 0; i < 400; ++i) t.update(-1.5 * kG, kG, 0.005, kTau_s);
  EXPECT_NEAR(t.value(), 1.5, 1e-6);
}

TEST(ThrustRatio, AveragesTheRotorsVibrationOut) {
  ThrustRatio t;
  // 140 Hz vibration of 3 m/s^2 on the body-z specific force in hover, at 1 kHz.
  double max_dev = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double f_z = -kG + 3.0 * std::sin(2.0 * 3.141592653589793 * 140.0 * 1e-3 * i);
    t.update(f_z, kG, 1e-3, kTau_s);
    if (i > 500) max_dev = std::max(max_dev, std::abs(t.value() - 1.0));
  }
  EXPECT_LT(max_dev, 0.01);  // 0.3 g of vibration is under 1 % of thrust after the low-pass
}

TEST(ThrustRatio, NeverNegativeAndUnmovedByInvalidInput) {
  ThrustRatio t;
  t.update(+kG, kG, 0.005, kTau_s);  // a free-fall or an upside-down reading: no thrust
  EXPECT_EQ(t.value(), 0.0);
  for (int i = 0; i < 100; ++i) t.update(+2.0 * kG, kG, 0.005, kTau_s);
  EXPECT_EQ(t.value(), 0.0);
  t.update(-kG, kG, 1.0, kTau_s);
  const double before = t.value();
  t.update(std::numeric_limits<double>::quiet_NaN(), kG, 0.005, kTau_s);
  t.update(-3.0 * kG, 0.0, 0.005, kTau_s);
  t.update(-3.0 * kG, kG, 0.0, kTau_s);
  t.update(-3.0 * kG, kG, -0.005, kTau_s);
  EXPECT_EQ(t.value(), before);
  t.reset();
  EXPECT_FALSE(t.primed());
  t.set(-0.4);
  EXPECT_EQ(t.value(), 0.0);
}

}  // namespace
