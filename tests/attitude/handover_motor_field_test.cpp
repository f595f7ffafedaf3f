// The motors' field the complementary fallback learns at a handover (attitude/handover_motor_field.hpp):
// from the handed attitude and the Earth-field reference it recovers the body vector, only when
// the raw field is disturbed and the motors run, and removes it in proportion to the thrust.
#include <gtest/gtest.h>

#include <cmath>

#include "insd/attitude/handover_motor_field.hpp"
#include "insd/navmath/angles.hpp"

namespace {

using insd::attitude::HandoverMotorField;
using insd::attitude::HandoverMotorFieldParams;
using insd::navmath::deg_to_rad;
using Phase = HandoverMotorField::Phase;

constexpr double kG = 9.8068;
constexpr double kDt = 0.01;

// Zurich's field (48.3 uT, dip 63.6 deg, declination 3.3 deg), a multirotor tilted 4 deg and
// heading 120 deg, its motors' field [2, -1, 4] uT per unit thrust ratio.
const Eigen::Vector3d kReference =
    insd::attitude::reference_field_ned_uT(48.3, deg_to_rad(63.6), deg_to_rad(3.3));
const Eigen::Vector3d kMotors_uT(2.0, -1.0, 4.0);
const Eigen::Quaterniond kAttitude = Eigen::Quaterniond(Eigen::AngleAxisd(deg_to_rad(120.0), Eigen::Vector3d::UnitZ()) *
                                                        Eigen::AngleAxisd(deg_to_rad(4.0), Eigen::Vector3d::UnitX()));

HandoverMotorFieldParams enabled() {
  HandoverMotorFieldParams p;
  p.enabled = true;
  return p;
}

// A second of the body-z specific force of thrust ratio r.
void hover(HandoverMotorField& m, const HandoverMotorFieldParams& p, double r, bool at_rest = false) {
  for (int i = 0; i < 100; ++i) observe_thrust(m, p, Eigen::Vector3d(0.0, 0.0, -r * kG), at_rest, kG, kDt);
}

Eigen::Vector3d reading(double r, int i) {
  // Deterministic +-0.4 uT "noise" that averages out over the window.
  const double n = 0.4 * std::sin(0.37 * i);
  return kAttitude.conjugate() * kReference + kMotors_uT * r + Eigen::Vector3d(n, -n, 0.5 * n);
}

}  // namespace

TEST(HandoverMotorField, LearnsTheMotorsVectorFromTheHandedAttitudeAndRemovesItWithTheThrust) {
  const HandoverMotorFieldParams p = enabled();
  HandoverMotorField m;
  hover(m, p, 1.05);
  EXPECT_NEAR(thrust_ratio(m), 1.05, 1e-3);  // low-passed over 0.1 s
  arm(m, p);
  decide(m, p, true);
  ASSERT_EQ(m.phase, Phase::kLearning);
  EXPECT_EQ(field_gain(m, p), 1.0);
  bool known = false;
  int i = 0;
  for (; !known && i < 1000; ++i) known = learn(m, p, kAttitude, reading(1.05, i), kReference, kDt);
  ASSERT_TRUE(known);
  EXPECT_NEAR(i * kDt, p.learn_s, 0.02);
  EXPECT_LT((m.coeff_uT - kMotors_uT).norm(), 0.05) << m.coeff_uT.transpose();
  EXPECT_EQ(field_gain(m, p), p.field_gain);  // the compensated field is trusted less
  // Climbing harder: the compensated reading is the Earth's field again.
  hover(m, p, 1.3);
  hover(m, p, 1.3);
  const Eigen::Vector3d earth_b = kAttitude.conjugate() * kReference;
  EXPECT_LT((compensate(m, kAttitude.conjugate() * kReference + kMotors_uT * 1.3) - earth_b).norm(), 0.1);
  // Landed, motors stopped: nothing is removed.
  hover(m, p, 1.0, true);
  EXPECT_EQ(thrust_ratio(m), 0.0);
  EXPECT_EQ(compensate(m, earth_b), earth_b);
}

TEST(HandoverMotorField, LearnsNothingFromAnUndisturbedFieldOrWithTheMotorsStoppedOrOffAVehicleWithout) {
  const HandoverMotorFieldParams p = enabled();
  HandoverMotorField undisturbed;
  hover(undisturbed, p, 1.0);
  arm(undisturbed, p);
  decide(undisturbed, p, false);  // the gate accepts the raw field: it is the Earth's
  EXPECT_EQ(undisturbed.phase, Phase::kNone);

  HandoverMotorField on_ground;
  hover(on_ground, p, 1.0, true);
  arm(on_ground, p);
  decide(on_ground, p, true);  // disturbed, but not by motors that are stopped
  EXPECT_EQ(on_ground.phase, Phase::kNone);

  HandoverMotorField ground_vehicle;  // params not enabled: not a multirotor
  hover(ground_vehicle, HandoverMotorFieldParams{}, 1.0);
  arm(ground_vehicle, HandoverMotorFieldParams{});
  EXPECT_EQ(ground_vehicle.phase, Phase::kNone);
  const Eigen::Vector3d raw(20.0, 1.0, 45.0);
  EXPECT_EQ(compensate(ground_vehicle, raw), raw);
}
