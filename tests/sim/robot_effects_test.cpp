// The robot's additions for the seed-grade scenarios (robot_effects.hpp): GNSS outages, magnet
// passes, the drive motors' vibration, and tilts held at rest up to 90 deg of pitch.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "insd/navmath/rotation.hpp"
#include "sim_fixture.hpp"

namespace insd::sim {
namespace {

using testing::kNoErrors;
using testing::kRestCourse;
using testing::run_max;

constexpr std::int64_t kBase_ns = SimSource::kLockstepBase_ns;

double sim_s(std::int64_t t_ns) { return static_cast<double>(t_ns - kBase_ns) * 1e-9; }

const std::string kIdealRest = std::string(kNoErrors) + kRestCourse +
                               "duration_s = 10.0\nmag_hard_iron_uT = [0.0, 0.0, 0.0]\n"
                               "mag_soft_iron = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n";

TEST(RobotEffects, NoFixInsideAGnssOutage) {
  const std::vector<SensorRecord> recs = run_max(kIdealRest + "gps_outages = [[3.0, 6.0]]\n");
  std::size_t before = 0, inside = 0, after = 0;
  for (const SensorRecord& r : recs) {
    if (r.kind != RecordKind::kGnss) continue;
    const double t = sim_s(r.gnss.t_ns);
    (t < 3.0 ? before : t < 6.0 ? inside : after) += 1;
  }
  EXPECT_EQ(inside, 0u);
  EXPECT_EQ(before, 15u);  // 5 Hz
  EXPECT_EQ(after, 20u);
}

TEST(RobotEffects, AMagnetPassAddsItsFieldOnlyInsideItsWindow) {
  const std::vector<SensorRecord> plain = run_max(kIdealRest);
  const std::vector<SensorRecord> magnet =
      run_max(kIdealRest + "magnet_passes = [[4.0, 6.0]]\nmagnet_field_ned_uT = [10.0, -4.0, 2.0]\n");
  ASSERT_EQ(plain.size(), magnet.size());
  bool saw_peak = false;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    if (plain[i].kind != RecordKind::kMag) continue;
    const double t = sim_s(plain[i].mag.t_ns);
    Eigen::Vector3d d;
    for (int k = 0; k < 3; ++k) d[k] = magnet[i].mag.mag_uT[k] - plain[i].mag.mag_uT[k];
    if (t < 4.0 || t >= 6.0) {
      EXPECT_EQ(d.norm(), 0.0) << "t = " << t;
    } else if (std::abs(t - 5.0) < 1e-9) {
      // Mid-pass: the whole field, in the body frame (heading 0, level: body = NED here).
      EXPECT_NEAR(d.x(), 10.0, 1e-9);
      EXPECT_NEAR(d.y(), -4.0, 1e-9);
      EXPECT_NEAR(d.z(), 2.0, 1e-9);
      saw_peak = true;
    } else {
      EXPECT_LT(d.norm(), std::sqrt(120.0) + 1e-9);
    }
  }
  EXPECT_TRUE(saw_peak);
}

TEST(RobotEffects, TheMotorsVibrateTheImuAtRestAndLeaveTheOtherStreamsAlone) {
  const std::string vib = "rotor_hz_hover = 37.0\nvibration_accel_rms_m_s2 = [0.4, 0.4, 0.6]\n"
                          "vibration_gyro_rms_deg_s = [0.5, 0.5, 0.3]\n";
  const std::vector<SensorRecord> plain = run_max(kIdealRest);
  const std::vector<SensorRecord> shaken = run_max(kIdealRest + vib);
  ASSERT_EQ(plain.size(), shaken.size());
  double sum2_accel_z = 0.0, sum2_gyro_x = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    if (plain[i].kind == RecordKind::kMag) {
      EXPECT_EQ(plain[i].mag.mag_uT, shaken[i].mag.mag_uT);
    } else if (plain[i].kind == RecordKind::kImu) {
      const double dz = shaken[i].imu.accel_m_s2[2] - plain[i].imu.accel_m_s2[2];
      const double dx = shaken[i].imu.gyro_rad_s[0] - plain[i].imu.gyro_rad_s[0];
      sum2_accel_z += dz * dz;
      sum2_gyro_x += dx * dx;
      ++n;
    }
  }
  ASSERT_EQ(n, 1000u);
  // The sine's rms as configured (sampled at 100 Hz, 37 Hz is not a sub-multiple of it).
  EXPECT_NEAR(std::sqrt(sum2_accel_z / static_cast<double>(n)), 0.6, 0.03);
  EXPECT_NEAR(std::sqrt(sum2_gyro_x / static_cast<double>(n)), 0.5 * M_PI / 180.0, 0.03 * M_PI / 180.0);
}

TEST(RobotEffects, ATiltHeldAtNinetyDegreesReadsGravityAlongTheNose) {
  const std::vector<SensorRecord> recs =
      run_max(std::string(kNoErrors) + "duration_s = 20.0\nramp_s = 3.0\n"
              "course = [{kind = \"slope\", duration_s = 20.0, pitch_deg = 90.0}]\n");
  bool checked = false;
  for (const SensorRecord& r : recs) {
    if (r.kind == RecordKind::kImu && std::abs(sim_s(r.imu.t_ns) - 10.0) < 1e-9) {
      EXPECT_NEAR(r.imu.accel_m_s2[0], 9.77, 0.01);  // body x up: the ground's reaction
      EXPECT_NEAR(r.imu.accel_m_s2[1], 0.0, 1e-9);
      EXPECT_NEAR(r.imu.accel_m_s2[2], 0.0, 1e-9);
      checked = true;
    }
    if (r.kind == RecordKind::kTruth && std::abs(sim_s(r.truth.t_ns) - 10.0) < 1e-9) {
      const Eigen::Vector3d e = navmath::euler_from_quat(navmath::to_eigen(r.truth.q_nb));
      EXPECT_NEAR(e.y(), M_PI / 2.0, 1e-6);
      EXPECT_EQ(r.truth.flags & kTruthMoving, 0u);  // held at rest
    }
  }
  EXPECT_TRUE(checked);
}

}  // namespace
}  // namespace insd::sim
