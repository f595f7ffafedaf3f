// The real INS estimator (libs/ins) into the PX4 messages: what EKF2 receives through a GNSS
// outage (variances growing, dead-reckoning quality, then recovery) and the AMSL altitude the
// estimator now fills from the fix's geoid separation.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/ins/ins_estimator.hpp"
#include "insd/px4/px4_messages.hpp"
#include "synthetic.hpp"

namespace insd::px4 {
namespace {

using ins::testing::fix_at;
using ins::testing::imu_at;
using ins::testing::to_ns;

constexpr double kGeoidSeparation_m = 30.0;  // alt_hae - alt_msl of the receiver

// At rest for 3 s, then north-east at 1 m/s^2 up to 10 m/s (a car-like course, heading = course).
ins::testing::Trajectory drive() {
  return [](double t) {
    ins::testing::Kinematics k;
    k.rpy_rad = {0.0, 0.0, 1.0};
    const double tm = std::max(0.0, t - 3.0), t_acc = 10.0;
    const double s = tm < t_acc ? 0.5 * tm * tm : 50.0 + 10.0 * (tm - t_acc);
    const double v = tm < t_acc ? tm : 10.0;
    const Eigen::Vector3d dir(std::cos(1.0), std::sin(1.0), 0.0);
    k.p_ned_m = s * dir;
    k.v_ned_m_s = v * dir;
    k.a_ned_m_s2 = (tm > 0.0 && tm < t_acc ? 1.0 : 0.0) * dir;
    return k;
  };
}

// [t0, t1) at 100 Hz IMU, GNSS at 5 Hz unless inside the outage.
void feed(ins::InsEstimator& est, double t0, double t1, bool gnss) {
  const auto traj = drive();
  for (int i = 0; i < static_cast<int>(std::lround((t1 - t0) * 100.0)); ++i) {
    const double t = t0 + i / 100.0;
    if (gnss && i % 20 == 0) {
      GnssFix fix = fix_at(traj, t - est.params().gnss_latency_s);
      fix.t_ns = to_ns(t);
      fix.alt_msl_m = fix.alt_hae_m - kGeoidSeparation_m;
      est.on_gnss(fix);
    }
    est.on_imu(imu_at(traj, t));
  }
}

TEST(Px4FromTheEstimator, AGnssOutageGrowsTheVariancesPx4ReceivesAndRecovers) {
  ins::InsEstimator est;
  est.configure(ins::InsParams{}, SiteInfo{});
  feed(est, 0.0, 40.0, true);
  NavState n;
  est.output(n);
  px4_msgs_msg_dds__VehicleOdometry_ odom{};
  px4_msgs_msg_dds__AuxGlobalPosition_ agp{};
  fill_vehicle_odometry(n, 0, 0, odom);
  ASSERT_TRUE(fill_aux_global_position(n, 0, 0, 1, agp));
  const float pos_var_at_loss = odom.position_variance[0] + odom.position_variance[1];
  const float vel_var_at_loss = odom.velocity_variance[0];
  const float eph_at_loss = agp.eph;
  EXPECT_EQ(odom.pose_frame, kPoseFrameNed);
  // AMSL: the estimator's ellipsoidal height less the fix's geoid separation.
  EXPECT_NEAR(agp.alt, n.alt_m - kGeoidSeparation_m, 1e-3);
  EXPECT_NEAR(n.alt_msl_m, n.alt_m - kGeoidSeparation_m, 1e-9);

  float prev = pos_var_at_loss;
  for (int k = 0; k < 20; ++k) {  // 20 s without GNSS
    feed(est, 40.0 + k, 41.0 + k, false);
    est.output(n);
    fill_vehicle_odometry(n, 0, 0, odom);
    const float now = odom.position_variance[0] + odom.position_variance[1];
    EXPECT_GT(now, prev) << "second " << k << " of the outage";
    prev = now;
  }
  ASSERT_TRUE(fill_aux_global_position(n, 0, 0, 1, agp));
  EXPECT_GT(prev, 2.0f * pos_var_at_loss);
  EXPECT_GT(odom.velocity_variance[0], vel_var_at_loss);
  EXPECT_GT(agp.eph, eph_at_loss);
  EXPECT_EQ(odom.quality, 25) << "dead reckoning";
  EXPECT_FALSE(std::isnan(odom.position[0])) << "still a position, with its variance";
  const float eph_at_return = agp.eph;

  // GNSS back: the absolute position (aux global position) recovers at once. VehicleOdometry
  // carries the local position (interfaces/insd/local_position.hpp), which by design takes no
  // step at a fix and so keeps its outage-grown variance, as a visual odometry's would.
  feed(est, 60.0, 65.0, true);
  est.output(n);
  fill_vehicle_odometry(n, 0, 0, odom);
  ASSERT_TRUE(fill_aux_global_position(n, 0, 0, 1, agp));
  EXPECT_LT(agp.eph, 0.5f * eph_at_return);
  EXPECT_GT(odom.quality, 25);
}

TEST(Px4FromTheEstimator, NoAmslAltitudeBeforeAFixGaveTheSeparation) {
  ins::InsEstimator est;
  est.configure(ins::InsParams{}, SiteInfo{});
  feed(est, 0.0, 2.0, false);
  NavState n;
  est.output(n);
  EXPECT_TRUE(std::isnan(n.alt_msl_m));
  px4_msgs_msg_dds__AuxGlobalPosition_ agp{};
  EXPECT_FALSE(fill_aux_global_position(n, 0, 0, 1, agp)) << "no position yet: nothing for EKF2";
}

}  // namespace
}  // namespace insd::px4
