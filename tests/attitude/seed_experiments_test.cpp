// The seed paper's experiments (section 4), on synthetic data with its chips' datasheet noise and
// a residual accelerometer bias of up to 10 mg (synthetic_imu.hpp seed_chips()):
//   - Fig. 9: 10 minutes level and static; pure RK4 gyro integration drifts in pitch, the EKF
//     does not (pitch error after 10 min within 0.1 deg of the error after 1 min);
//   - the pitch table (0, 60, 90 deg) and the yaw table (0, 60, 180 deg): every error under 1 deg.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/euler_model.hpp"
#include "insd/attitude/mekf.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic_imu.hpp"

namespace {

using insd::attitude::testing::SyntheticImu;
using insd::navmath::deg_to_rad;
using insd::navmath::rad_to_deg;
using insd::navmath::to_eigen;

template <class F>
void run(F& f, SyntheticImu& sim, const Eigen::Vector3d& omega, double seconds) {
  insd::ImuSample imu;
  insd::MagSample mag;
  const int n = static_cast<int>(std::lround(seconds / sim.dt_s()));
  for (int k = 0; k < n; ++k) {
    sim.step(omega, imu, mag);
    f.update_imu(to_eigen(imu.gyro_rad_s), to_eigen(imu.accel_m_s2), sim.dt_s());
    f.update_mag(to_eigen(mag.mag_uT), sim.dt_s());
  }
}

double pitch_error_deg(const Eigen::Quaterniond& est, const Eigen::Quaterniond& truth) {
  return rad_to_deg(insd::navmath::euler_from_quat(est).y() - insd::navmath::euler_from_quat(truth).y());
}

double yaw_error_deg(const Eigen::Quaterniond& est, const Eigen::Quaterniond& truth) {
  return rad_to_deg(insd::navmath::wrap_pi(insd::navmath::euler_from_quat(est).z() -
                                           insd::navmath::euler_from_quat(truth).z()));
}

// Fig. 9 without the EKF: eq. (1) integrated by RK4 from the gyro alone.
TEST(SeedFig9, PureRk4IntegrationDriftsInPitch) {
  SyntheticImu sim(insd::attitude::testing::seed_chips(), Eigen::Quaterniond::Identity());
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  insd::ImuSample imu;
  insd::MagSample mag;
  for (int k = 0; k < 60000; ++k) {
    sim.step(Eigen::Vector3d::Zero(), imu, mag);
    e = insd::attitude::euler_model::rk4_step(e, to_eigen(imu.gyro_rad_s), sim.dt_s());
  }
  EXPECT_GT(std::abs(rad_to_deg(e.y())), 5.0);  // 0.05 deg/s residual bias over 10 min
}

template <class F>
void expect_no_pitch_drift(F& f) {
  SyntheticImu sim(insd::attitude::testing::seed_chips(), Eigen::Quaterniond::Identity());
  run(f, sim, Eigen::Vector3d::Zero(), 60.0);
  const double after_1min = pitch_error_deg(f.q_nb(), sim.q_nb());
  run(f, sim, Eigen::Vector3d::Zero(), 540.0);
  const double after_10min = pitch_error_deg(f.q_nb(), sim.q_nb());
  EXPECT_NEAR(after_10min, after_1min, 0.1);
  EXPECT_LT(std::abs(after_10min), 1.0);
}

TEST(SeedFig9, EulerEkfHasNoPitchDriftOverTenMinutes) {
  insd::attitude::EulerEkf f;
  expect_no_pitch_drift(f);
}

TEST(SeedFig9, QuaternionEkfHasNoPitchDriftOverTenMinutes) {
  insd::attitude::Mekf f;
  expect_no_pitch_drift(f);
}

// Level for 5 s, turn about one body axis at 30 deg/s to the table's angle, hold 40 s (the heading
// correction's time constant is ~15 s).
template <class F>
void table_case(F& f, const Eigen::Vector3d& axis, double angle_deg, double& pitch_err,
                double& yaw_err) {
  SyntheticImu sim(insd::attitude::testing::seed_chips(), Eigen::Quaterniond::Identity());
  run(f, sim, Eigen::Vector3d::Zero(), 5.0);
  if (angle_deg > 0.0) run(f, sim, axis * deg_to_rad(30.0), angle_deg / 30.0);
  run(f, sim, Eigen::Vector3d::Zero(), 40.0);
  pitch_err = pitch_error_deg(f.q_nb(), sim.q_nb());
  yaw_err = yaw_error_deg(f.q_nb(), sim.q_nb());
}

TEST(SeedTables, QuaternionEkfPitchTableUnderOneDegree) {
  for (double angle : {0.0, 60.0, 90.0}) {
    insd::attitude::Mekf f;
    double pe = 0.0, ye = 0.0;
    table_case(f, Eigen::Vector3d::UnitY(), angle, pe, ye);
    EXPECT_LT(std::abs(pe), 1.0) << "pitch " << angle;
  }
}

TEST(SeedTables, QuaternionEkfYawTableUnderOneDegree) {
  for (double angle : {0.0, 60.0, 180.0}) {
    insd::attitude::Mekf f;
    double pe = 0.0, ye = 0.0;
    table_case(f, Eigen::Vector3d::UnitZ(), angle, pe, ye);
    EXPECT_LT(std::abs(ye), 1.0) << "yaw " << angle;
  }
}

TEST(SeedTables, EulerEkfPitchTableUnderOneDegreeAwayFromTheSingularity) {
  for (double angle : {0.0, 60.0}) {
    insd::attitude::EulerEkf f;
    double pe = 0.0, ye = 0.0;
    table_case(f, Eigen::Vector3d::UnitY(), angle, pe, ye);
    EXPECT_LT(std::abs(pe), 1.0) << "pitch " << angle;
  }
}

TEST(SeedTables, EulerEkfYawTableUnderOneDegree) {
  for (double angle : {0.0, 60.0, 180.0}) {
    insd::attitude::EulerEkf f;
    double pe = 0.0, ye = 0.0;
    table_case(f, Eigen::Vector3d::UnitZ(), angle, pe, ye);
    EXPECT_LT(std::abs(ye), 1.0) << "yaw " << angle;
  }
}

}  // namespace
