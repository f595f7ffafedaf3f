// The seed's position method (section 2.2): its filters, its sign correction, and the paper's
// own experiment (Fig. 12: from rest, 1 m in a straight line, stop) beside the INS.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "insd/ins/high_pass.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/seed_position.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic.hpp"

namespace insd::ins::testing {
namespace {

namespace wgs84 = navmath::wgs84;
using Eigen::Vector3d;

TEST(HighPass, RemovesAConstantAndPassesAStep) {
  HighPass3 hp;
  hp.set_cutoff(0.1);  // tau = 1.6 s
  hp.update(Vector3d::Constant(2.0), 0.01);
  Vector3d y = Vector3d::Zero();
  for (int i = 0; i < 3000; ++i) y = hp.update(Vector3d::Constant(2.0), 0.01);
  EXPECT_LT(y.norm(), 1e-6);  // a constant input dies away
  y = hp.update(Vector3d::Constant(3.0), 0.01);
  EXPECT_NEAR(y.x(), 1.0, 0.01);  // a step passes at once
}

// Fig. 12: rest, then 1 m north (0.5 m/s^2 for 1 s, 0.5 m/s for 1 s, -0.5 m/s^2 for 1 s), rest.
Kinematics one_metre(double t) {
  Kinematics k;
  const double t0 = 5.0, a = 0.5;
  const double tm = t - t0;
  double s = 0.0, v = 0.0, acc = 0.0;
  if (tm <= 0.0) {
  } else if (tm < 1.0) {
    s = 0.5 * a * tm * tm; v = a * tm; acc = a;
  } else if (tm < 2.0) {
    s = 0.25 + 0.5 * (tm - 1.0); v = 0.5;
  } else if (tm < 3.0) {
    const double u = tm - 2.0;
    s = 0.75 + 0.5 * u - 0.5 * a * u * u; v = 0.5 - a * u; acc = -a;
  } else {
    s = 1.0;
  }
  k.p_ned_m = {s, 0.0, 0.0};
  k.v_ned_m_s = {v, 0.0, 0.0};
  k.a_ned_m_s2 = {acc, 0.0, 0.0};
  return k;
}

struct Fig12 {
  double seed_m = 0.0;
  double ins_m = 0.0;
  double seed_min_vx = 0.0;  // most negative corrected forward velocity after the stop
  double raw_min_vx = 0.0;   // the same before the sign correction
};

// Runs both position models on the Fig. 12 motion, with white sensor noise of the ADIS16405
// class, the vibration of the robot's six motors while it moves (0.3 m/s^2, 0.02 rad/s: without
// it a simulated smooth motion is as quiet as rest), fixed random seeds (deterministic), and one GNSS
// fix at the start as in the paper.
Fig12 run_fig12() {
  std::mt19937 rng(12);
  std::normal_distribution<double> gyro_n(0.0, 6e-4 * std::sqrt(100.0));
  std::normal_distribution<double> accel_n(0.0, 3.3e-3 * std::sqrt(100.0));
  std::normal_distribution<double> unit(0.0, 1.0);
  SeedPosition seed;
  seed.configure(SeedParams{}, SiteInfo{});
  InsEstimator ins;
  ins.configure(InsParams{}, SiteInfo{});
  const Trajectory traj = one_metre;
  Fig12 r;
  for (int i = 0; i < 2000; ++i) {  // 20 s at 100 Hz
    const double t = i / 100.0;
    if (i == 150) {  // t = 1.5 s: after the static alignment, as the paper's first GPS fix
      const GnssFix fix = fix_at(traj, t);
      seed.on_gnss(fix);
      ins.on_gnss(fix);
    }
    ImuSample s = imu_at(traj, t);
    const bool moving = traj(t).v_ned_m_s.norm() > 0.0;
    for (int k = 0; k < 3; ++k) {
      s.gyro_rad_s[static_cast<std::size_t>(k)] += gyro_n(rng) + (moving ? 0.02 * unit(rng) : 0.0);
      s.accel_m_s2[static_cast<std::size_t>(k)] += accel_n(rng) + (moving ? 0.3 * unit(rng) : 0.0);
    }
    seed.on_imu(s);
    ins.on_imu(s);
    if (t > 8.0) {  // after the stop: the high-pass undershoot, before and after correction
      r.seed_min_vx = std::min(r.seed_min_vx, seed.velocity_body_m_s().x());
      r.raw_min_vx = std::min(r.raw_min_vx, seed.velocity_highpassed_body_m_s().x());
    }
    if (std::getenv("FIG12_TRACE") && i % 50 == 0) {
      NavState n;
      ins.output(n);
      std::printf("t %.1f ins p %.3f %.3f v %.3f %.3f %.3f valid %x health %x | seed v %.3f d %.3f\n", t,
                  n.p_ned_m[0], n.p_ned_m[1], n.v_ned_m_s[0], n.v_ned_m_s[1], n.v_ned_m_s[2],
                  n.validity, n.health, seed.velocity_body_m_s().x(), seed.displacement_ned_m().x());
    }
  }
  NavState a, b;
  seed.output(a);
  ins.output(b);
  r.seed_m = std::hypot(a.p_ned_m[0], a.p_ned_m[1]);
  r.ins_m = std::hypot(b.p_ned_m[0], b.p_ned_m[1]);
  std::printf("Fig. 12 (1 m straight line): seed %.3f m, ins %.3f m\n", r.seed_m, r.ins_m);
  return r;
}

TEST(SeedPosition, Fig12OneMetreDisplacementBothModels) {
  const Fig12 r = run_fig12();
  ::testing::Test::RecordProperty("seed_displacement_m", std::to_string(r.seed_m));
  ::testing::Test::RecordProperty("ins_displacement_m", std::to_string(r.ins_m));
  // The INS with ZUPT at both rests measures the metre; the seed's high-pass filters shorten it.
  EXPECT_NEAR(r.ins_m, 1.0, 0.05);
  EXPECT_GT(r.seed_m, 0.3);
  EXPECT_LT(r.seed_m, 1.1);
}

TEST(SeedPosition, SignCorrectionRemovesTheHighPassUndershoot) {
  // Without the correction the filtered velocity rings negative after the stop.
  const Fig12 r = run_fig12();
  EXPECT_LT(r.raw_min_vx, -0.05);
  EXPECT_GE(r.seed_min_vx, -SeedParams{}.sign_deadband_m_s);
}

TEST(SeedPosition, TiltedVehicleAtRestDoesNotMove) {
  // eq. (11): gravity removed through roll and pitch, so a tilted IMU at rest stays put.
  SeedPosition seed;
  seed.configure(SeedParams{}, SiteInfo{});
  const Trajectory still = [](double) {
    Kinematics k;
    k.rpy_rad = {navmath::deg_to_rad(8.0), navmath::deg_to_rad(-5.0), 0.4};
    return k;
  };
  seed.on_gnss(fix_at(still, 0.0));
  for (int i = 0; i < 3000; ++i) seed.on_imu(imu_at(still, i / 100.0));
  EXPECT_LT(seed.displacement_ned_m().norm(), 0.01);
}

TEST(SeedPosition, PositionIsTheFirstFixPlusTheDisplacement) {
  SeedPosition seed;
  seed.configure(SeedParams{}, SiteInfo{});
  NavState n;
  seed.output(n);
  EXPECT_FALSE(n.validity & kNavPositionValid);
  const Trajectory traj = one_metre;
  const GnssFix first = fix_at(traj, 0.0);
  seed.on_gnss(first);
  GnssFix later = fix_at(traj, 0.0);
  later.lat_deg += 0.01;  // not re-anchored: the paper uses the first fix only
  seed.on_gnss(later);
  seed.output(n);
  EXPECT_TRUE(n.validity & kNavPositionValid);
  EXPECT_NEAR(n.lat_deg, first.lat_deg, 1e-9);
  EXPECT_NEAR(n.origin_lat_deg, first.lat_deg, 1e-9);
}

}  // namespace
}  // namespace insd::ins::testing
