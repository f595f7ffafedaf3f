// The gyro's body-z scale-factor error as an INS state (error_state.hpp kGyroScaleZ, issue 17,
// item 4): a multirotor's long turns and yaw spins make a 1-2 % error degrees of heading per turn.
// Flown on the simulated multirotor (config/sim-uav.toml's sensors) through figure-eights at
// +-30 deg/s with a 2 % gyro scale-factor sigma drawn by the simulator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <toml++/toml.h>

#include "insd/ins/ins_options.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "uav_flight_runner.hpp"

namespace insd::ins {
namespace {

using navmath::rad_to_deg;

constexpr const char* kEights = R"(duration_s = 130.0
random_seed = 42
gyro_scale_sigma = 0.02
motor_field_uT = [2.0, -1.0, 4.0]
flight = [
  { kind = "hover", duration_s = 5.0 },
  { kind = "takeoff", duration_s = 10.0, height_m = 30.0 },
  { kind = "hover", duration_s = 3.0 },
  { kind = "leg", duration_s = 6.0, forward_m_s = 8.0 },
  { kind = "leg", duration_s = 12.0, forward_m_s = 8.0, yaw_rate_deg_s = 30.0 },
  { kind = "leg", duration_s = 12.0, forward_m_s = 8.0, yaw_rate_deg_s = -30.0 },
  { kind = "leg", duration_s = 12.0, forward_m_s = 8.0, yaw_rate_deg_s = 30.0 },
  { kind = "leg", duration_s = 12.0, forward_m_s = 8.0, yaw_rate_deg_s = -30.0 },
  { kind = "yaw", duration_s = 10.0, yaw_deg = 360.0 },
  { kind = "leg", duration_s = 12.0, forward_m_s = 8.0, yaw_rate_deg_s = 30.0 },
  { kind = "leg", duration_s = 12.0, forward_m_s = 8.0, yaw_rate_deg_s = -30.0 },
  { kind = "hover", duration_s = 4.0 },
  { kind = "land", duration_s = 12.0 },
  { kind = "hover", duration_s = 6.0 },
]
)";

struct ScaleRun {
  double heading_rmse_deg = 0.0;
  double scale = 0.0, scale_sd = 0.0;
};

ScaleRun fly(const testing::UavFlight& f, const std::string& ins_options) {
  const testing::UavRun run = testing::run_ins(f, VehicleKind::kMultirotor, ins_options);
  EXPECT_GT(run.samples.size(), 10000u);
  double sum = 0.0;
  for (const testing::UavSample& s : run.samples) {
    const double e = navmath::quat_log(s.q_nb_true * s.q_nb_est.conjugate()).z();  // about NED down
    sum += e * e;
  }
  const double n = static_cast<double>(std::max<std::size_t>(run.samples.size(), 1));
  return {rad_to_deg(std::sqrt(sum / n)), run.gyro_scale_z, run.gyro_scale_z_sd};
}

TEST(GyroScaleState, AutoByDefaultSoOnForAMultirotorOnly) {
  InsParams p{};
  ASSERT_TRUE(load_ins_params(toml::table{}, VehicleKind::kMultirotor, p).is_ok());
  EXPECT_TRUE(p.gyro_scale_state);
  EXPECT_GT(p.gyro_scale_state_sigma, 0.0);
  ASSERT_TRUE(load_ins_params(toml::table{}, VehicleKind::kGround, p).is_ok());
  EXPECT_FALSE(p.gyro_scale_state);
  ASSERT_TRUE(load_ins_params(toml::table{}, VehicleKind::kGeneric, p).is_ok());
  EXPECT_FALSE(p.gyro_scale_state);
  ASSERT_TRUE(load_ins_params(toml::parse("gyro_scale_state = \"on\""), VehicleKind::kGround, p).is_ok());
  EXPECT_TRUE(p.gyro_scale_state);
}

TEST(GyroScaleState, TurnsTeachTheSimulatedScaleAndTheHeadingHoldsThroughThem) {
  const testing::UavFlight f = testing::fly_uav(kEights);
  const double truth = testing::simulated_gyro_z_scale(f);
  const ScaleRun with = fly(f, "gyro_scale_state = \"auto\"");
  const ScaleRun without = fly(f, "gyro_scale_state = \"off\"");
  std::printf("simulated z scale %.4f, learnt %.4f (sigma %.4f); heading RMSE %.2f deg, without the state %.2f deg\n",
              truth, with.scale, with.scale_sd, with.heading_rmse_deg, without.heading_rmse_deg);
  // Measured: simulated -0.0148, learnt -0.0155 (sigma 0.0009); heading RMSE 0.58 deg, without
  // the state 1.56 deg (at 4 sigma of what the filter claimed).
  // The draw must be big enough to matter, or the test says nothing.
  ASSERT_GT(std::abs(truth), 0.005);
  EXPECT_LT(std::abs(with.scale - truth), std::max(3.0 * with.scale_sd, 0.002));
  EXPECT_LT(with.heading_rmse_deg, 0.75 * without.heading_rmse_deg);
  // Off, the state never moves.
  EXPECT_EQ(without.scale, 0.0);
}

}  // namespace
}  // namespace insd::ins
