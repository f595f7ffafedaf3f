// The simulated truth is kinematically consistent and the ideal IMU readings agree with it.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/sim/course.hpp"
#include "sim_fixture.hpp"

namespace insd::sim {
namespace {

using navmath::to_eigen;

struct Paired {
  std::vector<Truth> truth;
  std::vector<ImuSample> imu;
};

// Truth and IMU records of one ideal lockstep run over the default course.
Paired ideal_default_course(double duration_s, double imu_rate_hz = 100.0) {
  Paired p;
  for (const SensorRecord& r :
       testing::run_max("ideal_sensors = true\nmag_enabled = false\ngps_enabled = false\n"
                        "duration_s = " + std::to_string(duration_s) + "\nimu_rate_hz = " +
                        std::to_string(imu_rate_hz) + "\n")) {
    if (r.kind == RecordKind::kTruth) p.truth.push_back(r.truth);
    if (r.kind == RecordKind::kImu) p.imu.push_back(r.imu);
  }
  return p;
}

constexpr double kDt = 0.01;
const double kLat = navmath::deg_to_rad(-0.2105);

TEST(SimKinematics, IntegratedTruthVelocityGivesTruthPosition) {
  const Paired run = ideal_default_course(63.0);
  ASSERT_EQ(run.truth.size(), 6300u);
  Eigen::Vector3d p = to_eigen(run.truth.front().p_ned_m);
  double worst = 0.0;
  for (std::size_t k = 1; k < run.truth.size(); ++k) {
    p += 0.5 * kDt * (to_eigen(run.truth[k - 1].v_ned_m_s) + to_eigen(run.truth[k].v_ned_m_s));
    worst = std::max(worst, (p - to_eigen(run.truth[k].p_ned_m)).norm());
  }
  EXPECT_LT(worst, 0.01);
  // And the course really went somewhere: ~50 m of driving, up and down a hill.
  EXPECT_GT(to_eigen(run.truth.back().p_ned_m).head<2>().norm(), 30.0);
}

TEST(SimKinematics, IntegratedIdealGyroGivesTruthAttitude) {
  const Paired run = ideal_default_course(63.0);
  const Eigen::Vector3d earth_rate_ned = navmath::wgs84::earth_rate_ned(kLat);
  Eigen::Quaterniond q = to_eigen(run.truth.front().q_nb);
  double worst_rad = 0.0;
  for (std::size_t k = 1; k < run.imu.size(); ++k) {
    // The gyro measures w_ib; the truth frame turns with the Earth, so remove w_ie.
    auto w_nb = [&](std::size_t i, const Eigen::Quaterniond& att) {
      return Eigen::Vector3d(to_eigen(run.imu[i].gyro_rad_s) - att.conjugate() * earth_rate_ned);
    };
    const Eigen::Vector3d w = 0.5 * (w_nb(k - 1, q) + w_nb(k, q));
    q = (q * navmath::quat_exp(w * kDt)).normalized();
    worst_rad = std::max(worst_rad, navmath::angle_between(q, to_eigen(run.truth[k].q_nb)));
  }
  EXPECT_LT(navmath::rad_to_deg(worst_rad), 0.02);
  // Without removing the Earth rate the same integration would be off by ~0.26 deg: it is there.
}

TEST(SimKinematics, IdealAccelInNedPlusGravityIsTheTruthAcceleration) {
  // At 1 kHz, so the central difference's own error (jerk steps x dt, at the ramps' ends) stays
  // well below the tolerance; 47 s covers rest, drive, turn and the whole hill.
  const Paired run = ideal_default_course(47.0, 1000.0);
  constexpr double kDt1k = 0.001;
  double worst = 0.0, peak_accel = 0.0;
  for (std::size_t k = 1; k + 1 < run.truth.size(); ++k) {
    const Eigen::Vector3d dv_dt =
        (to_eigen(run.truth[k + 1].v_ned_m_s) - to_eigen(run.truth[k - 1].v_ned_m_s)) / (2 * kDt1k);
    const double height = 2850.0 - run.truth[k].p_ned_m[2];
    const Eigen::Vector3d g{0.0, 0.0, navmath::wgs84::normal_gravity_m_s2(kLat, height)};
    const Eigen::Vector3d a = to_eigen(run.truth[k].q_nb) * to_eigen(run.imu[k].accel_m_s2) + g;
    worst = std::max(worst, (a - dv_dt).norm());
    peak_accel = std::max(peak_accel, dv_dt.norm());
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(peak_accel, 0.2);  // the course does accelerate
  EXPECT_LT(peak_accel, 0.6);  // within max_accel (0.5) plus the turns' centripetal part
}

TEST(SimKinematics, MotionIsSmoothWithoutJumps) {
  const Paired run = ideal_default_course(63.0);
  double worst_dv = 0.0, worst_dgyro = 0.0, peak_rate = 0.0;
  for (std::size_t k = 1; k < run.truth.size(); ++k) {
    peak_rate = std::max(peak_rate, to_eigen(run.imu[k].gyro_rad_s).norm());
    worst_dv = std::max(worst_dv, (to_eigen(run.truth[k].v_ned_m_s) -
                                   to_eigen(run.truth[k - 1].v_ned_m_s)).norm());
    worst_dgyro = std::max(worst_dgyro, (to_eigen(run.imu[k].gyro_rad_s) -
                                         to_eigen(run.imu[k - 1].gyro_rad_s)).norm());
  }
  EXPECT_LT(worst_dv, 0.6 * kDt);  // |dv| <= a_max * dt: no velocity step
  // Rates ramp: the largest step of the angular rate in one sample is a few percent of the
  // peak rate (a jump would be the whole rate at once).
  EXPECT_GT(navmath::rad_to_deg(peak_rate), 14.0);
  EXPECT_LT(worst_dgyro, 0.05 * peak_rate);
}

TEST(SimKinematics, IdealAccelAtRestReadsMinusGravityAndGyroReadsEarthRate) {
  std::vector<SensorRecord> recs = testing::run_max(std::string("ideal_sensors = true\nduration_s = 2.0\n") +
                                                    testing::kRestCourse);
  const double g = navmath::wgs84::normal_gravity_m_s2(kLat, 2850.0);
  const Eigen::Vector3d earth = navmath::wgs84::earth_rate_ned(kLat);  // heading 0: body = NED
  std::size_t n = 0;
  for (const SensorRecord& r : recs) {
    if (r.kind != RecordKind::kImu) continue;
    ++n;
    EXPECT_NEAR(r.imu.accel_m_s2[0], 0.0, 1e-12);
    EXPECT_NEAR(r.imu.accel_m_s2[1], 0.0, 1e-12);
    EXPECT_NEAR(r.imu.accel_m_s2[2], -g, 1e-12);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.imu.gyro_rad_s[i], earth[i], 1e-15);
  }
  EXPECT_EQ(n, 200u);
  EXPECT_GT(g, 9.77);  // Quito: equator and 2.8 km up, lighter than 9.80665
  EXPECT_LT(g, 9.78);
}

TEST(SimCourse, TurnChangesHeadingByRateTimesDurationMinusRamp) {
  const std::vector<SensorRecord> recs = testing::run_max(
      "ideal_sensors = true\nduration_s = 6.0\nramp_s = 1.0\ninitial_heading_deg = 10.0\n"
      "course = [{kind = \"turn\", duration_s = 6.0, yaw_rate_deg_s = 15.0}]\n");
  const Truth* last = nullptr;
  for (const SensorRecord& r : recs) {
    if (r.kind == RecordKind::kTruth) last = &r.truth;
  }
  ASSERT_NE(last, nullptr);
  const double yaw_deg = navmath::rad_to_deg(navmath::euler_from_quat(to_eigen(last->q_nb)).z());
  EXPECT_NEAR(yaw_deg, 10.0 + 15.0 * (6.0 - 1.0), 0.05);  // the last sample is 10 ms short
}

TEST(SimCourse, SlopeClimbsAndLevelsOut) {
  Course c;
  std::string err;
  ASSERT_TRUE(c.build({{SegmentKind::kSlope, 8.0, 1.0, 0.0, navmath::deg_to_rad(10.0)}}, 0.5, 1.0, err)) << err;
  EXPECT_NEAR(c.at(4.0).pitch_rad, navmath::deg_to_rad(10.0), 1e-12);
  EXPECT_NEAR(c.at(0.0).pitch_rad, 0.0, 1e-12);
  EXPECT_NEAR(c.at(7.999999).pitch_rad, 0.0, 1e-6);
  EXPECT_NEAR(c.at(4.0).speed_m_s, 1.0, 1e-12);
}

TEST(SimCourse, LoopsAfterItsPeriod) {
  Course c;
  std::string err;
  ASSERT_TRUE(c.build({{SegmentKind::kStraight, 10.0, 1.0, 0.0, 0.0},
                       {SegmentKind::kTurn, 5.0, -1.0, 0.2, 0.0}},
                      0.5, 1.0, err));
  EXPECT_DOUBLE_EQ(c.period_s(), 15.0);
  EXPECT_NEAR(c.at(17.5).yaw_rate_rad_s, 0.0, 1e-12);  // back in the straight
  EXPECT_NEAR(c.at(27.5).yaw_rate_rad_s, 0.2, 1e-12);  // in the second turn
  // The second pass starts at the first pass's final speed: no jump at the loop.
  EXPECT_NEAR(c.at(15.0).speed_m_s, c.at(14.999).speed_m_s, 1e-9);
}

TEST(SimCourse, RejectsAnEmptyCourse) {
  Course c;
  std::string err;
  EXPECT_FALSE(c.build({}, 0.5, 1.0, err));
  EXPECT_FALSE(err.empty());
}

}  // namespace
}  // namespace insd::sim
