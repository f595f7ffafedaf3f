// The multirotor truth is self-consistent and physically right: its acceleration integrates to its
// velocity and position, the accelerometer reads R^T (a - g) whose body-horizontal part is the
// rotor drag -k (v_b - R^T w), the gyro integrates to its attitude, the tilt follows the thrust,
// and the plan's segments do what they say.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/sim/multirotor_truth.hpp"
#include "multirotor_fixture.hpp"

namespace insd::sim {
namespace {

using navmath::to_eigen;

constexpr double kImuDt = 0.005;  // config/sim-uav.toml: 200 Hz
const double kLat = navmath::deg_to_rad(47.4080);
constexpr double kOriginAlt = 548.0;

struct Paired {
  std::vector<Truth> truth;
  std::vector<ImuSample> imu;
};

Paired clean_run(const std::string& overrides) {
  Paired p;
  for (const SensorRecord& r : testing::run_uav(std::string(testing::kUavClean) + overrides)) {
    if (r.kind == RecordKind::kTruth) p.truth.push_back(r.truth);
    if (r.kind == RecordKind::kImu) p.imu.push_back(r.imu);
  }
  return p;
}

const navmath::wgs84::Geodetic kOrigin{kLat, navmath::deg_to_rad(8.5077), kOriginAlt};

Eigen::Vector3d gravity_at(const Truth& t) { return gravity_ned_m_s2(kOrigin, to_eigen(t.p_ned_m)); }

// What the accelerometer measures, in NED, for acceleration a (relative to the Earth) at t:
// the inertial acceleration a + 2 w_ie x v minus gravity.
Eigen::Vector3d specific_force_ned(const Truth& t, const Eigen::Vector3d& a) {
  return a + 2.0 * navmath::wgs84::earth_rate_ned(kLat).cross(to_eigen(t.v_ned_m_s)) - gravity_at(t);
}

// A steady-state flight in a constant wind (no gusts): 20 m up, 30 s forwards at 6 m/s, 20 s
// sideways at 3 m/s, back down.
std::string steady_flight(const char* wind = "[2.0, -3.0, 0.0]") {
  return std::string("duration_s = 110.0\ngust_sigma_m_s = [0.0, 0.0, 0.0]\nwind_ned_m_s = ") + wind + "\n"
    "initial_heading_deg = 30.0\n"
    "flight = [{kind = \"hover\", duration_s = 2.0}, {kind = \"takeoff\", duration_s = 10.0, height_m = 20.0},"
    " {kind = \"leg\", duration_s = 30.0, forward_m_s = 6.0}, {kind = \"leg\", duration_s = 20.0, right_m_s = 3.0},"
    " {kind = \"hover\", duration_s = 8.0}, {kind = \"yaw\", duration_s = 10.0, yaw_deg = 120.0},"
    " {kind = \"land\", duration_s = 15.0}, {kind = \"hover\", duration_s = 15.0}]\n";
}

TEST(MultirotorTruth, IntegratedAccelerationGivesVelocityAndIntegratedVelocityGivesPosition) {
  SimSource sim;
  ASSERT_TRUE(testing::configure_uav(sim, "").is_ok());
  const SimSettings& s = sim.settings();
  FlightPlan plan;
  std::string error;
  ASSERT_TRUE(plan.build(s.uav.segments, s.max_accel_m_s2, s.ramp_s, error)) << error;
  std::mt19937_64 rng(7);
  WindModel wind(s.uav.wind, rng);
  MultirotorTruth truth(&plan, {kLat, navmath::deg_to_rad(8.5077), kOriginAlt}, 0.5, 0.3,
                        Eigen::Vector3d(20.0, 1.0, 40.0));
  MultirotorSample prev = truth.sample(wind);
  Eigen::Vector3d v = prev.v_ned_m_s, p = prev.p_ned_m;
  double worst_v = 0.0, worst_p = 0.0, peak_a = 0.0;
  for (int k = 1; k * kImuDt <= plan.duration_s(); ++k) {
    truth.advance_to(k * kImuDt);
    wind.step(kImuDt, rng);
    const MultirotorSample now = truth.sample(wind);
    v += 0.5 * kImuDt * (prev.a_ned_m_s2 + now.a_ned_m_s2);
    p += 0.5 * kImuDt * (prev.v_ned_m_s + now.v_ned_m_s);
    worst_v = std::max(worst_v, (v - now.v_ned_m_s).norm());
    worst_p = std::max(worst_p, (p - now.p_ned_m).norm());
    peak_a = std::max(peak_a, now.a_ned_m_s2.norm());
    prev = now;
  }
  EXPECT_LT(worst_v, 2e-4);  // trapezoid error only (a missing term would be metres per second)
  EXPECT_LT(worst_p, 5e-3);
  EXPECT_GT(peak_a, 1.0);    // the flight does accelerate (turn while moving: v * yaw rate)
  EXPECT_NEAR(prev.p_ned_m.z(), 0.0, 1e-9);  // landed where it took off, height-wise
}

TEST(MultirotorTruth, AccelerometerReadsSpecificForceOverTheWholeFlight) {
  const Paired run = clean_run("duration_s = 116.0\n");
  ASSERT_EQ(run.truth.size(), 23200u);
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < run.truth.size(); ++k) {
    const Eigen::Vector3d dv_dt =
        (to_eigen(run.truth[k + 1].v_ned_m_s) - to_eigen(run.truth[k - 1].v_ned_m_s)) / (2.0 * kImuDt);
    const Eigen::Vector3d f_ned = to_eigen(run.truth[k].q_nb) * to_eigen(run.imu[k].accel_m_s2);
    worst = std::max(worst, (f_ned - specific_force_ned(run.truth[k], dv_dt)).norm());
  }
  EXPECT_LT(worst, 2e-4);  // central-difference error 5e-5; without Coriolis it would be 7e-4, gravity 9.8
}

TEST(MultirotorTruth, AccelerometerSeesTheRotorDragNotTheTilt) {
  const Paired run = clean_run(steady_flight());
  const double k_drag = 0.3;  // config/sim-uav.toml
  const Eigen::Vector3d wind{2.0, -3.0, 0.0};
  double worst = 0.0, peak_drag = 0.0;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    const Truth& t = run.truth[i];
    if (-t.p_ned_m[2] < 3.0) continue;  // inside the ground layer the wind is weaker
    const Eigen::Matrix3d r_bn = to_eigen(t.q_nb).toRotationMatrix().transpose();
    const Eigen::Vector3d air_b = r_bn * (to_eigen(t.v_ned_m_s) - wind);
    const Eigen::Vector3d f = to_eigen(run.imu[i].accel_m_s2);
    // Body x/y: the drag alone, during accelerations too (the tilt puts all else on body z).
    worst = std::max(worst, std::hypot(f.x() + k_drag * air_b.x(), f.y() + k_drag * air_b.y()));
    peak_drag = std::max(peak_drag, std::hypot(f.x(), f.y()));
    ++checked;
  }
  EXPECT_GT(checked, 15000u);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(peak_drag, 0.3 * 6.0);  // 6 m/s forwards, 6.8 m/s through the air
}

TEST(MultirotorTruth, SteadyLevelFlightTiltsIntoTheAirflowByAtanOfDragOverGravity) {
  const Paired run = clean_run(steady_flight("[0.0, 0.0, 0.0]"));
  const std::size_t k = static_cast<std::size_t>(30.0 / kImuDt);  // mid-way along the forward leg
  const Truth& t = run.truth[k];
  const Eigen::Vector3d rpy = navmath::euler_from_quat(to_eigen(t.q_nb));
  const double g = gravity_at(t).norm();
  EXPECT_NEAR(to_eigen(t.v_ned_m_s).norm(), 6.0, 1e-9);
  // Nose down ~10.4 deg; the Earth's Coriolis (7e-4 m/s^2 at 6 m/s) and the local vertical's lean
  // (1.6e-4 rad per km from the origin) account for the last 1e-4 rad.
  EXPECT_NEAR(rpy.y(), -std::atan(0.3 * 6.0 / g), 1e-4);
  EXPECT_NEAR(rpy.x(), 0.0, 1e-4);
  EXPECT_NEAR(rpy.z(), navmath::deg_to_rad(30.0), 1e-9);
  // Unaccelerated: the accelerometer reads g in all, the drag -k v along body x (backwards) and
  // the thrust g cos(pitch) along body -z; the tilt lets the thrust's lean balance the drag.
  const Eigen::Vector3d f = to_eigen(run.imu[k].accel_m_s2);
  EXPECT_NEAR(f.norm(), g, 1e-3);
  EXPECT_NEAR(f.x(), -0.3 * 6.0 * std::cos(rpy.y()), 1e-3);
  EXPECT_NEAR(f.z(), -g * std::cos(rpy.y()), 1e-3);
}

TEST(MultirotorTruth, TiltFollowsTheThrustWhenAccelerating) {
  // Accelerating forwards in still air at max_accel: the thrust leans forwards (nose down) by
  // atan((a + k v) / g); the body z axis stays along the total force direction.
  const Paired run = clean_run(steady_flight("[0.0, 0.0, 0.0]"));
  double worst = 0.0, max_pitch_deg = 0.0;
  for (std::size_t k = 1; k + 1 < run.truth.size(); ++k) {
    const Truth& t = run.truth[k];
    const Eigen::Vector3d a =
        (to_eigen(run.truth[k + 1].v_ned_m_s) - to_eigen(run.truth[k - 1].v_ned_m_s)) / (2.0 * kImuDt);
    // Thrust + drag = m (a - g): the thrust (along body up) is m (a - g + k P v_b) rotated to NED,
    // and the drag's body-z part is zero, so body up is along a - g + k v (NED, up = -z).
    const Eigen::Vector3d thrust_dir = (specific_force_ned(t, a) + 0.3 * to_eigen(t.v_ned_m_s)).normalized();
    const Eigen::Vector3d body_up = -(to_eigen(t.q_nb) * Eigen::Vector3d::UnitZ());
    worst = std::max(worst, std::acos(std::min(1.0, thrust_dir.dot(body_up))));
    max_pitch_deg = std::max(max_pitch_deg, -navmath::rad_to_deg(navmath::euler_from_quat(to_eigen(t.q_nb)).y()));
  }
  EXPECT_LT(navmath::rad_to_deg(worst), 1e-3);
  EXPECT_GT(max_pitch_deg, 15.0);  // 2 m/s^2 of acceleration + drag at 3 m/s: 16.5 deg
}

TEST(MultirotorTruth, GyroIntegratesToTheAttitudeInGustyWind) {
  const Paired run = clean_run("duration_s = 116.0\ngust_sigma_m_s = [1.5, 1.5, 0.5]\n");
  const Eigen::Vector3d earth = navmath::wgs84::earth_rate_ned(kLat);
  Eigen::Quaterniond q = to_eigen(run.truth[0].q_nb);
  double worst_deg = 0.0, peak_rate = 0.0;
  for (std::size_t k = 1; k < run.truth.size(); ++k) {
    auto body_rate = [&](std::size_t i) {
      const Eigen::Matrix3d r_bn = to_eigen(run.truth[i].q_nb).toRotationMatrix().transpose();
      return Eigen::Vector3d(to_eigen(run.imu[i].gyro_rad_s) - r_bn * earth);
    };
    const Eigen::Vector3d w0 = body_rate(k - 1), w1 = body_rate(k);
    // Second order: mid-point rate plus the coning correction.
    const Eigen::Vector3d dtheta = 0.5 * kImuDt * (w0 + w1) + kImuDt * kImuDt / 12.0 * w0.cross(w1);
    q = (q * navmath::quat_exp(dtheta)).normalized();
    worst_deg = std::max(worst_deg, navmath::rad_to_deg(navmath::angle_between(q, to_eigen(run.truth[k].q_nb))));
    peak_rate = std::max(peak_rate, w1.norm());
  }
  EXPECT_LT(worst_deg, 0.05);  // integration error only, over 116 s
  EXPECT_GT(navmath::rad_to_deg(peak_rate), 15.0);  // the spin and the turn
}

TEST(MultirotorTruth, SidewaysLegMovesSidewaysAtConstantHeading) {
  const Paired run = clean_run(steady_flight());
  const double heading = navmath::deg_to_rad(30.0);
  // The sideways leg: 42-62 s; its steady part after the ramp (1.875 * 6.7 m/s / 2 m/s^2 = 6.3 s).
  double worst_yaw = 0.0, worst_dir = 0.0;
  for (double t_s = 50.0; t_s < 61.0; t_s += 0.5) {
    const Truth& t = run.truth[static_cast<std::size_t>(t_s / kImuDt)];
    const Eigen::Vector3d v = to_eigen(t.v_ned_m_s);
    worst_yaw = std::max(worst_yaw, std::abs(navmath::euler_from_quat(to_eigen(t.q_nb)).z() - heading));
    worst_dir = std::max(worst_dir, std::abs(navmath::wrap_pi(std::atan2(v.y(), v.x()) - (heading + M_PI / 2))));
    EXPECT_NEAR(v.norm(), 3.0, 1e-9);
    EXPECT_NEAR(v.z(), 0.0, 1e-12);
  }
  EXPECT_LT(worst_yaw, 1e-9);
  EXPECT_LT(worst_dir, 1e-9);
}

TEST(MultirotorTruth, TakeoffYawSpinAndLandingDoWhatThePlanSays) {
  const Paired run = clean_run(steady_flight());
  auto at = [&](double t_s) -> const Truth& { return run.truth[static_cast<std::size_t>(std::lround(t_s / kImuDt))]; };
  auto yaw_deg = [](const Truth& t) { return navmath::rad_to_deg(navmath::euler_from_quat(to_eigen(t.q_nb)).z()); };
  EXPECT_NEAR(at(1.0).p_ned_m[2], 0.0, 1e-12);            // on the ground
  EXPECT_NEAR(at(12.0).p_ned_m[2], -20.0, 1e-6);          // took off to 20 m
  const Eigen::Vector3d p_before_spin = to_eigen(at(70.0).p_ned_m);
  EXPECT_NEAR(yaw_deg(at(70.0)), 30.0, 1e-7);
  EXPECT_NEAR(yaw_deg(at(80.0)), 150.0, 1e-3);             // 120 deg spin
  EXPECT_LT((to_eigen(at(80.0).p_ned_m) - p_before_spin).norm(), 1e-9);  // in place
  EXPECT_NEAR(at(95.0).p_ned_m[2], 0.0, 1e-6);             // landed
  EXPECT_LT(to_eigen(at(100.0).v_ned_m_s).norm(), 1e-12);
  // On the ground, motors off: level to the local vertical (which leans 3e-5 rad from the tangent
  // frame's down 190 m from the origin), and the accelerometer reads gravity alone.
  const Eigen::Vector3d rpy = navmath::euler_from_quat(to_eigen(at(100.0).q_nb));
  const double lean_rad = std::hypot(at(100.0).p_ned_m[0], at(100.0).p_ned_m[1]) / 6.37e6;
  EXPECT_GT(lean_rad, 1e-5);
  EXPECT_NEAR(std::hypot(rpy.x(), rpy.y()), lean_rad, 0.01 * lean_rad);
  EXPECT_NEAR(to_eigen(run.imu[static_cast<std::size_t>(100.0 / kImuDt)].accel_m_s2).norm(),
              gravity_at(at(100.0)).norm(), 1e-9);
}

TEST(MultirotorTruth, ALandingOnHigherGroundStopsThereWithTheMotorsOff) {
  // Take off to 20 m, land on a roof 8 m above the pad (height_m of the land segment).
  const Paired run = clean_run(
      "duration_s = 60.0\ngust_sigma_m_s = [0.0, 0.0, 0.0]\n"
      "flight = [{kind = \"hover\", duration_s = 2.0}, {kind = \"takeoff\", duration_s = 10.0, height_m = 20.0},"
      " {kind = \"leg\", duration_s = 20.0, forward_m_s = 5.0}, {kind = \"land\", duration_s = 12.0, height_m = 8.0},"
      " {kind = \"hover\", duration_s = 16.0}]\n");
  auto at = [&](double t_s) -> const Truth& { return run.truth[static_cast<std::size_t>(std::lround(t_s / kImuDt))]; };
  EXPECT_NEAR(at(20.0).p_ned_m[2], -20.0, 1e-6);
  EXPECT_NEAR(at(50.0).p_ned_m[2], -8.0, 1e-6);  // on the roof
  EXPECT_LT(to_eigen(at(50.0).v_ned_m_s).norm(), 1e-12);
  // Motors off on the roof: the accelerometer reads gravity alone (no drag, no thrust).
  EXPECT_NEAR(to_eigen(run.imu[static_cast<std::size_t>(50.0 / kImuDt)].accel_m_s2).norm(), gravity_at(at(50.0)).norm(),
              1e-9);
  // A landing must come from above the ground it lands on.
  SimSource sim;
  const Status st = testing::configure_uav(
      sim, "flight = [{kind = \"takeoff\", duration_s = 5.0, height_m = 10.0},"
           " {kind = \"land\", duration_s = 5.0, height_m = 12.0}]\n");
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("not above the ground it lands on"), std::string::npos) << st.message();
}

TEST(MultirotorTruth, GravityLeansWithTheLocalVerticalAwayFromTheOrigin) {
  const Eigen::Vector3d g0 = gravity_ned_m_s2(kOrigin, Eigen::Vector3d::Zero());
  const Eigen::Vector3d g_east = gravity_ned_m_s2(kOrigin, Eigen::Vector3d(0.0, 1000.0, 0.0));
  const Eigen::Vector3d g_up = gravity_ned_m_s2(kOrigin, Eigen::Vector3d(0.0, 0.0, -100.0));
  EXPECT_NEAR(g0.x(), 0.0, 1e-12);
  EXPECT_NEAR(g0.y(), 0.0, 1e-12);
  EXPECT_NEAR(g0.z(), navmath::wgs84::normal_gravity_m_s2(kLat, kOriginAlt), 1e-12);
  // 1 km east the vertical leans 1 km / R back towards the origin (gravity points west in the
  // origin's frame) and the tangent plane is 8 cm above the ellipsoid.
  EXPECT_NEAR(g_east.y() / g_east.norm(), -1000.0 / 6.39e6, 2e-6);
  EXPECT_NEAR(g_up.norm(), navmath::wgs84::normal_gravity_m_s2(kLat, kOriginAlt + 100.0), 1e-9);
}

TEST(MultirotorTruth, MotionIsSmoothWithoutJumps) {
  const Paired run = clean_run("duration_s = 116.0\n");
  double worst_dgyro = 0.0, worst_daccel = 0.0;
  for (std::size_t k = 1; k < run.truth.size(); ++k) {
    worst_dgyro = std::max(worst_dgyro, (to_eigen(run.imu[k].gyro_rad_s) - to_eigen(run.imu[k - 1].gyro_rad_s)).norm());
    worst_daccel = std::max(worst_daccel, (to_eigen(run.imu[k].accel_m_s2) - to_eigen(run.imu[k - 1].accel_m_s2)).norm());
  }
  // No step: per 5 ms sample the rate changes by less than 0.3 deg/s, the force by 0.05 m/s^2
  // (a gust makes the rate wiggle, never jump).
  EXPECT_LT(navmath::rad_to_deg(worst_dgyro), 0.3);
  EXPECT_LT(worst_daccel, 0.05);
}

TEST(MultirotorSource, SameRandomSeedGivesBitIdenticalRecordsAndAnotherDoesNot) {
  const std::vector<SensorRecord> a = testing::run_uav("duration_s = 30.0\nrandom_seed = 5\n");
  const std::vector<SensorRecord> b = testing::run_uav("duration_s = 30.0\nrandom_seed = 5\n");
  const std::vector<SensorRecord> c = testing::run_uav("duration_s = 30.0\nrandom_seed = 6\n");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 15000u);
  std::size_t imu_differs_c = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].kind, b[i].kind);
    ASSERT_EQ(a[i].t_ns(), b[i].t_ns());
    if (a[i].kind == RecordKind::kImu) {
      ASSERT_EQ(a[i].imu.gyro_rad_s, b[i].imu.gyro_rad_s) << i;
      ASSERT_EQ(a[i].imu.accel_m_s2, b[i].imu.accel_m_s2) << i;
      if (i < c.size() && c[i].kind == RecordKind::kImu && c[i].imu.accel_m_s2 != a[i].imu.accel_m_s2) ++imu_differs_c;
    }
    if (a[i].kind == RecordKind::kMag) {
      ASSERT_EQ(a[i].mag.mag_uT, b[i].mag.mag_uT) << i;
    }
    if (a[i].kind == RecordKind::kGnss) {
      ASSERT_EQ(a[i].gnss.lat_deg, b[i].gnss.lat_deg) << i;
      ASSERT_EQ(a[i].gnss.alt_msl_m, b[i].gnss.alt_msl_m) << i;
    }
    if (a[i].kind == RecordKind::kTruth) {
      ASSERT_EQ(a[i].truth.q_nb, b[i].truth.q_nb) << i;
    }
  }
  EXPECT_GT(imu_differs_c, 5000u);
}

TEST(MultirotorSource, PushesInTimestampOrderWithTruthBeforeItsImuSample) {
  const std::vector<SensorRecord> recs = testing::run_uav("duration_s = 10.0\n");
  for (std::size_t i = 1; i < recs.size(); ++i) {
    ASSERT_LE(recs[i - 1].t_ns(), recs[i].t_ns());
    if (recs[i].kind == RecordKind::kImu) {
      ASSERT_EQ(recs[i - 1].kind, RecordKind::kTruth);
    }
  }
}

TEST(MultirotorSource, RefusesAPlanThatDoesNotEndOnTheGround) {
  SimSource sim;
  const Status st = testing::configure_uav(
      sim, "flight = [{kind = \"takeoff\", duration_s = 5.0, height_m = 10.0}, {kind = \"hover\", duration_s = 5.0}]\n");
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("ends on the ground"), std::string::npos) << st.message();
  SimSource moving_on_ground;
  EXPECT_FALSE(testing::configure_uav(moving_on_ground,
                                      "flight = [{kind = \"leg\", duration_s = 5.0, forward_m_s = 2.0}]\n").is_ok());
}

}  // namespace
}  // namespace insd::sim
