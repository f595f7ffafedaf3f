// Alignment on any vehicle, through the INS adapter's records: a slow ground robot whose motors
// shake its IMU (the rest detector never fires, it never reaches align_speed_m_s) aligns from
// averaged gravity and its low-speed GNSS course; a multirotor armed on the pad aligns from
// averaged gravity and the magnetometer; without a heading source and standing still the
// estimator says it waits for a heading. And the averager itself: vibration passes, turning does
// not.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include "insd/ins/gravity_averager.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/seed_position.hpp"
#include "insd/ins/stationary_alignment.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic.hpp"

namespace insd::ins {
namespace {

using Eigen::Vector3d;
using testing::Kinematics;
using testing::Trajectory;

const Vector3d kField_uT(22.0, 1.5, 42.0);  // ~62 deg of dip

// A vehicle standing at yaw psi until t_go_s, then accelerating at 0.4 m/s^2 along its body x
// axis to cruise_m_s, straight on (a robot creeping off; with cruise 0, standing for good).
Trajectory creeping(double psi_rad, double t_go_s, double cruise_m_s, double roll_rad = 0.0,
                    double pitch_rad = 0.0) {
  return testing::move(psi_rad, psi_rad, t_go_s, 0.4, std::max(cruise_m_s, 1e-9), roll_rad, pitch_rad);
}

// Motors: a sine at a rotor/motor frequency on every axis plus broadband noise, on both the
// accelerometer and the gyro; far beyond the rest detector's thresholds.
struct Vibration {
  double accel_amp_m_s2 = 1.2, accel_noise_m_s2 = 0.3;
  double gyro_amp_rad_s = 0.03, gyro_noise_rad_s = 0.01;
  double hz = 37.0;
};

struct Drive {
  InsEstimator est;
  std::mt19937_64 rng{7};
  double first_fix_s = -1.0;
  double aligned_s = -1.0;
  NavState nav{};
  NavState at_alignment{};  // the first output that said it had aligned
  NavState before_fix{};  // the last output before the first fix
};

struct Scenario {
  Trajectory traj;
  InsParams params;
  SiteInfo site;
  bool mag = true;
  double first_fix_s = 3.0;  // GNSS from then on, at 5 Hz with 0.05 m/s of velocity noise
  bool gnss = true;
  double duration_s = 40.0;
  Vibration vib{};
  Vector3d accel_bias_m_s2{0.05, -0.04, 0.03};  // 5 mg
};

double yaw_error_deg(const NavState& nav, const Trajectory& traj, double t_s) {
  return navmath::rad_to_deg(navmath::wrap_pi(nav.euler_rad[2] - traj(t_s).rpy_rad.z()));
}

void run(const Scenario& sc, Drive& r) {
  r.est.configure(sc.params, sc.site);
  testing::SensorErrors err;
  err.gyro_bias_rad_s = Vector3d(0.004, -0.003, 0.005);  // a few tenths of a deg/s
  err.accel_bias_m_s2 = sc.accel_bias_m_s2;
  std::normal_distribution<double> n01(0.0, 1.0);
  const int steps = static_cast<int>(sc.duration_s * 100.0);
  for (int i = 1; i <= steps; ++i) {
    const double t = i * 0.01;
    ImuSample s = testing::imu_at(sc.traj, t, err);
    for (int a = 0; a < 3; ++a) {
      const double ph = 2.0 * M_PI * sc.vib.hz * t + 1.3 * a;
      s.accel_m_s2[a] += sc.vib.accel_amp_m_s2 * std::sin(ph) + sc.vib.accel_noise_m_s2 * n01(r.rng);
      s.gyro_rad_s[a] += sc.vib.gyro_amp_rad_s * std::sin(ph + 0.5) + sc.vib.gyro_noise_rad_s * n01(r.rng);
    }
    r.est.on_imu(s);
    if (sc.mag && i % 2 == 0) {
      MagSample m = testing::mag_at(sc.traj, t, kField_uT);
      for (int a = 0; a < 3; ++a) m.mag_uT[a] += 0.3 * n01(r.rng);
      r.est.on_mag(m);
    }
    if (sc.gnss && t >= sc.first_fix_s && i % 20 == 0) {
      GnssFix f = testing::fix_at(sc.traj, t);
      const Kinematics k = sc.traj(t);
      const double vn = k.v_ned_m_s.x() + 0.05 * n01(r.rng), ve = k.v_ned_m_s.y() + 0.05 * n01(r.rng);
      f.speed_m_s = std::hypot(vn, ve);
      f.course_deg = navmath::rad_to_deg(std::atan2(ve, vn));
      if (r.first_fix_s < 0.0) {
        r.first_fix_s = t;
        r.est.output(r.before_fix);
      }
      r.est.on_gnss(f);
    }
    if (r.aligned_s < 0.0 && i % 10 == 0) {
      r.est.output(r.at_alignment);
      if (r.at_alignment.alignment != 0) r.aligned_s = t;
    }
  }
  r.est.output(r.nav);
}

InsParams ground_params() {
  InsParams p;
  p.course_heading = true;
  p.nhc = true;
  return p;
}

InsParams multirotor_params() {
  InsParams p;
  p.course_heading = false;
  p.nhc = false;
  return p;
}

SiteInfo site_with_field() {
  SiteInfo s;
  s.field_ned_uT = {kField_uT.x(), kField_uT.y(), kField_uT.z()};
  return s;
}

TEST(Alignment, TheVibrationKeepsTheRestDetectorOff) {
  // The premise of the tests below: no clean rest, ever.
  Scenario sc{creeping(1.0, 5.0, 0.8), ground_params(), SiteInfo{}, false};
  sc.duration_s = 6.0;
  Drive r;
  run(sc, r);
  EXPECT_FALSE(r.est.core().state().rest.at_rest());
  EXPECT_EQ(r.est.core().state().levelled_by, AlignedBy::kGravityAveraged);
}

TEST(Alignment, ASlowVibratingRobotAlignsFromGravityAndItsLowSpeedCourse) {
  // Motors running from the start, standing 5 s, then 0.8 m/s: never a rest, never 2 m/s. No
  // magnetometer: the heading can only come from the course.
  const double psi = navmath::deg_to_rad(-130.0);
  Scenario sc{creeping(psi, 5.0, 0.8), ground_params(), SiteInfo{}, false};
  Drive r;
  run(sc, r);
  // Before the first fix it said why it had not aligned: no fix, no heading.
  EXPECT_EQ(r.before_fix.alignment, static_cast<std::uint8_t>(AlignmentKind::kNone));
  EXPECT_TRUE(r.before_fix.alignment_wait & kAlignWaitGnss);
  EXPECT_TRUE(r.before_fix.alignment_wait & kAlignWaitHeading);
  ASSERT_GT(r.aligned_s, 0.0) << "never aligned";
  EXPECT_LT(r.aligned_s - r.first_fix_s, 15.0);
  EXPECT_EQ(r.nav.alignment, static_cast<std::uint8_t>(AlignmentKind::kGnssCourse));
  EXPECT_EQ(r.nav.alignment_wait, 0);
  EXPECT_TRUE(r.nav.validity & kNavPositionValid);
  EXPECT_LT(std::abs(yaw_error_deg(r.nav, sc.traj, sc.duration_s)), 3.0);
  // The heading's sigma at the start was honest: the filter converged rather than locked.
  EXPECT_LT(std::sqrt(r.nav.att_var_rad2[2]), navmath::deg_to_rad(5.0));
}

TEST(Alignment, ASlowVibratingRobotWithAMagnetometerAlignsBeforeItMoves) {
  const double psi = navmath::deg_to_rad(75.0);
  Scenario sc{creeping(psi, 20.0, 0.8), ground_params(), site_with_field(), true};
  sc.duration_s = 30.0;
  Drive r;
  run(sc, r);
  ASSERT_GT(r.aligned_s, 0.0) << "never aligned";
  EXPECT_LT(r.aligned_s, 4.0);  // two gravity blocks and the field's mean
  EXPECT_EQ(r.nav.alignment, static_cast<std::uint8_t>(AlignmentKind::kGravityAveraged));
  EXPECT_LT(std::abs(yaw_error_deg(r.nav, sc.traj, sc.duration_s)), 3.0);
}

// A multirotor armed on the pad at 140 deg: slightly tilted on its legs (2, -3 deg), rotors
// spinning harder than the robot's motors, no GNSS for its first 3 s. The simulated UAV flights'
// rotors at hover (plugins/sim/flights): 1-1.5 m/s^2 rms at the rotor frequency plus 0.8 m/s^2
// broadband; 1.5 deg/s rms plus 1 deg/s on the gyro.
Scenario armed_on_the_pad() {
  Scenario sc{creeping(navmath::deg_to_rad(140.0), 1e9, 0.0, navmath::deg_to_rad(2.0), navmath::deg_to_rad(-3.0)),
              multirotor_params(), site_with_field(), true};
  sc.duration_s = 20.0;
  sc.vib.accel_amp_m_s2 = 2.0;
  sc.vib.accel_noise_m_s2 = 0.8;
  sc.vib.gyro_amp_rad_s = 0.037;
  sc.vib.gyro_noise_rad_s = 0.017;
  sc.vib.hz = 43.0;
  return sc;
}

TEST(Alignment, AMultirotorArmedOnThePadAlignsFromAveragedGravityAndTheMagnetometer) {
  const Scenario sc = armed_on_the_pad();
  Drive r;
  run(sc, r);
  ASSERT_GT(r.aligned_s, 0.0) << "never aligned";
  EXPECT_LT(r.aligned_s, r.first_fix_s);  // before its first fix: two blocks and the field
  EXPECT_EQ(r.before_fix.alignment, static_cast<std::uint8_t>(AlignmentKind::kGravityAveraged));
  EXPECT_EQ(r.before_fix.alignment_wait, kAlignWaitGnss);  // aligned; its position waits for a fix
  EXPECT_EQ(r.nav.alignment, static_cast<std::uint8_t>(AlignmentKind::kGravityAveraged));
  EXPECT_EQ(r.nav.alignment_wait, 0);
  EXPECT_FALSE(r.est.core().state().rest.at_rest());
  EXPECT_LT(std::abs(yaw_error_deg(r.nav, sc.traj, sc.duration_s)), 3.0);
  // Levelled from the vibrating mean (the gyro's 0.3 deg/s bias, not learnt without a rest, moves
  // the tilt afterwards while the accelerometer bias absorbs it: that is the filter's business).
  EXPECT_NEAR(navmath::rad_to_deg(r.at_alignment.euler_rad[0]), 2.0, 0.7);
  EXPECT_NEAR(navmath::rad_to_deg(r.at_alignment.euler_rad[1]), -3.0, 0.7);
  EXPECT_LT(std::abs(yaw_error_deg(r.at_alignment, sc.traj, r.aligned_s)), 3.0);
}

// The same pad with the accelerometer's z offset at 46 mg (an MPU-9250's is +-80 mg raw): the
// blocks' norm is 0.45 m/s^2 short of gravity, which a fixed 0.3 m/s^2 norm test refused for as
// long as the motors ran (a quick take-off's draw did not align until it landed, 130 s later).
// The norm test allows the bias's prior (3 sigma along the gravity axis) beside acceleration.
TEST(Alignment, AnAccelerometerOffsetAlongGravityDoesNotKeepTheAveragedGravityOut) {
  Scenario sc = armed_on_the_pad();
  sc.accel_bias_m_s2 = Vector3d(0.05, -0.04, 0.45);
  Drive r;
  run(sc, r);
  ASSERT_GT(r.aligned_s, 0.0) << "never aligned";
  std::printf("z offset 0.45 m/s^2: aligned at %.1f s\n", r.aligned_s);
  EXPECT_LT(r.aligned_s, 2.4);  // measured 2.1 s: two one-second blocks and the field
  EXPECT_LT(r.aligned_s, r.first_fix_s);
  EXPECT_EQ(r.nav.alignment, static_cast<std::uint8_t>(AlignmentKind::kGravityAveraged));
  EXPECT_NEAR(navmath::rad_to_deg(r.at_alignment.euler_rad[0]), 2.0, 0.7);
  EXPECT_NEAR(navmath::rad_to_deg(r.at_alignment.euler_rad[1]), -3.0, 0.7);
}

TEST(Alignment, WithoutAHeadingSourceAndStandingItSaysItWaitsForAHeading) {
  // A multirotor (its course is not its heading) without a magnetometer, or a robot that stands:
  // levelled, positioned, and honest that its heading is unknown.
  for (const bool ground : {false, true}) {
    Scenario sc{creeping(0.5, 1e9, 0.0), ground ? ground_params() : multirotor_params(),
                SiteInfo{}, false};
    sc.duration_s = 30.0;
    Drive r;
    run(sc, r);
    EXPECT_EQ(r.nav.alignment, static_cast<std::uint8_t>(AlignmentKind::kNone)) << ground;
    EXPECT_EQ(r.nav.alignment_wait, kAlignWaitHeading) << ground;
    EXPECT_TRUE(r.nav.health & kHealthInitialising);
  }
}

TEST(Alignment, AClearlyDisturbedFieldGivesNoHeading) {
  // A magnet beside the pad: the averaged field's norm is 40 % off the site's.
  const MagHeading h = mag_heading_of(1.4 * kField_uT, RollPitch{}, 0.0, kField_uT, 0.0, 0.0,
                                      MagHeadingLimits{0.03, 0.087, 0.15, 0.087});
  EXPECT_FALSE(h.usable);
  // A mild one (5 % of the norm) is used, with the sigma it allows: wider than the floor.
  const MagHeading mild = mag_heading_of(1.05 * kField_uT, RollPitch{}, 0.0, kField_uT, 0.0, 0.0,
                                         MagHeadingLimits{0.03, 0.01, 0.15, 0.087});
  ASSERT_TRUE(mild.usable);
  EXPECT_GT(mild.sigma_rad, 0.05);
  EXPECT_LT(mild.sigma_rad, 0.2);
}

TEST(Alignment, AFieldNothingHasMeasuredYetWidensTheGateAndTheSigma) {
  // A multirotor levelled in a hover: the reading carries its motors' field, [5, -4, 8] uT here,
  // which the plain gate refuses. With that field's 1-sigma unknown (10 uT, the motor-field
  // prior) the reading gives a heading whose sigma covers what such a field turns it by.
  const Vector3d reading = kField_uT + Vector3d(5.0, -4.0, 8.0);
  MagHeadingLimits lim{0.03, 0.087, 0.15, 0.087};
  EXPECT_FALSE(mag_heading_of(reading, RollPitch{}, 0.0, kField_uT, 0.0, 0.0, lim).usable);
  lim.unknown_field_uT = 10.0;
  const MagHeading h = mag_heading_of(reading, RollPitch{}, 0.0, kField_uT, 0.0, 0.0, lim);
  ASSERT_TRUE(h.usable);
  const double turned_rad = std::abs(navmath::wrap_pi(h.yaw_rad));  // the true heading is 0
  EXPECT_GT(turned_rad, 0.05);
  EXPECT_GT(h.sigma_rad, std::atan2(10.0, kField_uT.head<2>().norm()));
  EXPECT_LT(turned_rad, 2.0 * h.sigma_rad);
}

TEST(Alignment, TheSeedSaysHowItAlignedOrWhatItWaitsFor) {
  // position_model = "seed": levelled from the first sample, heading from the magnetometer, or
  // from the course at align_speed_m_s without one; its displacement starts at the first fix.
  const Trajectory standing = creeping(0.7, 1e9, 0.0);
  SeedPosition with_mag, without_mag;
  with_mag.configure(SeedParams{}, SiteInfo{});
  without_mag.configure(SeedParams{}, SiteInfo{});
  for (int i = 1; i <= 200; ++i) {
    const double t = i * 0.01;
    with_mag.on_imu(testing::imu_at(standing, t));
    without_mag.on_imu(testing::imu_at(standing, t));
    with_mag.on_mag(testing::mag_at(standing, t, kField_uT));
  }
  NavState a, b;
  with_mag.output(a);
  without_mag.output(b);
  EXPECT_EQ(a.alignment, static_cast<std::uint8_t>(AlignmentKind::kStatic));
  EXPECT_EQ(a.alignment_wait, kAlignWaitGnss);
  EXPECT_EQ(b.alignment, static_cast<std::uint8_t>(AlignmentKind::kNone));
  EXPECT_EQ(b.alignment_wait, kAlignWaitGnss | kAlignWaitHeading | kAlignWaitSpeed);
  without_mag.on_gnss(testing::fix_at(standing, 2.0));
  without_mag.output(b);
  EXPECT_EQ(b.alignment_wait, kAlignWaitHeading | kAlignWaitSpeed);
}

TEST(GravityAverager, VibrationPassesTurningDoesNot) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  GravityAverager::Thresholds thr;
  auto feed = [&](GravityAverager& g, double rate_rad_s, double seconds) {
    for (int i = 0; i < static_cast<int>(seconds * 100.0); ++i) {
      const double t = i * 0.01;
      const Vector3d f = Vector3d(0.3, -0.2, -9.79) + Vector3d::Constant(1.5 * std::sin(2 * M_PI * 31 * t)) +
                         Vector3d(n01(rng), n01(rng), n01(rng)) * 0.5;
      g.add_imu(Vector3d(0.0, 0.0, rate_rad_s), f, 0.01, Vector3d::Zero());
    }
  };
  GravityAverager still;
  still.configure(thr, 9.8);
  feed(still, 0.0, 0.95);
  EXPECT_FALSE(still.steady());  // one block is not yet a steady mean
  feed(still, 0.0, 1.2);
  ASSERT_TRUE(still.steady());
  EXPECT_NEAR((still.specific_force_mean_b() - Vector3d(0.3, -0.2, -9.79)).norm(), 0.0, 0.1);
  // Its sigma is honest for white noise (a sine averages out faster): below the configured
  // align_tilt_sigma_deg's 3 deg, so it does not widen the filter's tilt.
  EXPECT_LT(still.tilt_sigma_rad(), navmath::deg_to_rad(3.0));
  EXPECT_GT(still.noise_density_m_s2_sqrt_hz(), 0.1);
  GravityAverager turning;
  turning.configure(thr, 9.8);
  feed(turning, navmath::deg_to_rad(20.0), 5.0);
  EXPECT_FALSE(turning.steady());
}

}  // namespace
}  // namespace insd::ins
