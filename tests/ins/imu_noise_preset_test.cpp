// The IMU's noise follows the configured chip: the preset a source names in its site reaches the
// INS (sim, imu_i2c, imu_can, a replayed data set), an explicit option wins over it, an unknown
// chip is an error naming the valid ones, and a site that names none keeps the declared defaults
// (the ADIS16405's). The simulator's noise is the same preset's, so it simulates what the INS
// assumes; the vehicle's vibration is kept apart from the chip's noise.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/asl/dataset_info.hpp"
#include "insd/config/validate.hpp"
#include "insd/fixed_name.hpp"
#include "insd/imu_io/can_config.hpp"
#include "insd/imu_io/i2c_config.hpp"
#include "insd/imu_noise_presets.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/navmath/angles.hpp"
#include "multirotor_fixture.hpp"
#include "sim_fixture.hpp"

namespace insd::ins::testing {
namespace {

SiteInfo site_with(std::string_view imu_model, VehicleKind vehicle = VehicleKind::kGround) {
  SiteInfo site;
  site.vehicle = vehicle;
  copy_name(site.imu_model, imu_model);
  return site;
}

// What an InsEstimator configured as the runtime configures it (options + the source's site) uses.
InsParams configured(const SiteInfo& site, const char* options = "") {
  InsEstimator est;
  const Status st = est.configure(PluginConfig{toml::parse(options), "estimator ekf", "", site});
  EXPECT_TRUE(st.is_ok()) << st.message();
  return est.params();
}

void expect_preset(const InsParams& p, const ImuNoisePreset& preset) {
  EXPECT_EQ(p.imu_model, preset.name);
  EXPECT_EQ(p.gyro_noise_rad_s_sqrt_hz, preset.gyro_noise_rad_s_sqrt_hz);
  EXPECT_EQ(p.accel_noise_m_s2_sqrt_hz, preset.accel_noise_m_s2_sqrt_hz);
  EXPECT_EQ(p.gyro_bias_walk_rad_s2_sqrt_hz, preset.gyro_bias_walk_rad_s2_sqrt_hz);
  EXPECT_EQ(p.accel_bias_walk_m_s3_sqrt_hz, preset.accel_bias_walk_m_s3_sqrt_hz);
}

TEST(ImuNoisePresets, TheChoicesAreTheTablesNames) {
  std::string names;
  for (const ImuNoisePreset& p : kImuNoisePresets) names += (names.empty() ? "" : "|") + std::string(p.name);
  EXPECT_EQ(names, kImuModelChoices);
  EXPECT_EQ(default_imu_noise_preset().name, "adis16405");
}

TEST(ImuNoisePresets, EveryPresetReachesTheInsFromTheSite) {
  for (const ImuNoisePreset& preset : kImuNoisePresets) {
    SCOPED_TRACE(std::string(preset.name));
    expect_preset(configured(site_with(preset.name)), preset);
  }
  // The chips differ: a preset that did not arrive would read as the ADIS16405's.
  EXPECT_NE(imu_noise_preset("mpu9250")->gyro_noise_rad_s_sqrt_hz,
            default_imu_noise_preset().gyro_noise_rad_s_sqrt_hz);
}

TEST(ImuNoisePresets, NoChipKeepsTheDeclaredDefaultsWhichAreTheAdis16405s) {
  const InsParams p = configured(SiteInfo{});
  expect_preset(p, default_imu_noise_preset());
  const InsParams d{};  // the struct's defaults are the declaration's
  EXPECT_EQ(p.gyro_noise_rad_s_sqrt_hz, d.gyro_noise_rad_s_sqrt_hz);
  EXPECT_EQ(p.accel_bias_walk_m_s3_sqrt_hz, d.accel_bias_walk_m_s3_sqrt_hz);
  EXPECT_EQ(p.gyro_noise_rad_s_sqrt_hz, 6.0e-4);  // the car drives' digits rest on these doubles
  EXPECT_EQ(p.accel_noise_m_s2_sqrt_hz, 3.3e-3);
}

TEST(ImuNoisePresets, AnExplicitNoiseOptionWinsOverThePreset) {
  const InsParams p = configured(site_with("mpu9250"), "gyro_noise_rad_s_sqrt_hz = 1.0e-3\naccel_bias_walk_m_s3_sqrt_hz = 5.0e-4");
  const ImuNoisePreset mpu = *imu_noise_preset("mpu9250");
  EXPECT_EQ(p.gyro_noise_rad_s_sqrt_hz, 1.0e-3);
  EXPECT_EQ(p.accel_bias_walk_m_s3_sqrt_hz, 5.0e-4);
  EXPECT_EQ(p.accel_noise_m_s2_sqrt_hz, mpu.accel_noise_m_s2_sqrt_hz) << "the others stay the chip's";
  EXPECT_EQ(p.gyro_bias_walk_rad_s2_sqrt_hz, mpu.gyro_bias_walk_rad_s2_sqrt_hz);
}

// Beyond the noise rows, a chip may say its gyro scale-factor error and what its own offset trim
// leaves of the accelerometer's turn-on bias (the seed robot's INS tilt at rest depends on it).
TEST(ImuNoisePresets, TheSeedChipSetsTheScaleFactorTermAndTheTrimmedBiasPrior) {
  const InsParams seed = configured(site_with("itg3200-adxl345"));
  EXPECT_DOUBLE_EQ(seed.gyro_scale_sigma, 0.02);       // ITG-3200 +-6 % as 3 sigma
  EXPECT_DOUBLE_EQ(seed.accel_bias_init_m_s2, 0.044);  // ADXL345 15.6 mg/LSB trim, / sqrt(12)
  const InsParams none = configured(SiteInfo{});        // unknown chip: no term, uncalibrated MEMS
  EXPECT_DOUBLE_EQ(none.gyro_scale_sigma, 0.0);
  EXPECT_DOUBLE_EQ(none.accel_bias_init_m_s2, 0.5);
  EXPECT_DOUBLE_EQ(configured(site_with("mpu9250")).accel_bias_init_m_s2, 0.5);
  const InsParams forced =
      configured(site_with("itg3200-adxl345"), "accel_bias_init_m_s2 = 0.3\ngyro_scale_sigma = 0.0");
  EXPECT_DOUBLE_EQ(forced.accel_bias_init_m_s2, 0.3);  // the explicit option wins
  EXPECT_DOUBLE_EQ(forced.gyro_scale_sigma, 0.0);
}

TEST(ImuNoisePresets, TheImuModelOptionOverridesTheSitesChip) {
  expect_preset(configured(site_with("mpu9250"), "imu_model = \"bmi088\""), *imu_noise_preset("bmi088"));
  expect_preset(configured(SiteInfo{}, "imu_model = \"icm20948\""), *imu_noise_preset("icm20948"));
}

TEST(ImuNoisePresets, AnUnknownChipIsAnErrorNamingTheValidOnes) {
  // From a source (a data set's imu_model is not validated against the INS's choices).
  InsEstimator est;
  const Status st = est.configure(PluginConfig{toml::table{}, "estimator ekf", "", site_with("l3gd20")});
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("l3gd20"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find(kImuModelChoices), std::string::npos) << st.message();
  // From the option: the runtime's validation against the declared choices.
  std::vector<config::Issue> issues;
  (void)config::validate(toml::parse("imu_model = \"l3gd20\""), ins_options(), "test.toml", "[estimator.ekf.ins]", issues);
  ASSERT_EQ(issues.size(), 1u);
  for (const ImuNoisePreset& p : kImuNoisePresets)
    EXPECT_NE(issues[0].message.find("\"" + std::string(p.name) + "\""), std::string::npos) << issues[0].format();
}

TEST(ImuNoisePresets, TheSimulatorNamesTheChipItImitatesAndSimulatesItsNoise) {
  struct Case {
    bool multirotor;
    const char* overrides;
    const char* chip;
  };
  for (const Case& c : {Case{false, "", "itg3200-adxl345"}, Case{true, "", "mpu9250"},
                        Case{false, "imu_model = \"bmi088\"", "bmi088"}}) {
    SCOPED_TRACE(c.chip);
    sim::SimSource sim;
    const Status st = c.multirotor ? sim::testing::configure_uav(sim, c.overrides)
                                   : sim::testing::configure(sim, c.overrides);
    ASSERT_TRUE(st.is_ok()) << st.message();
    const SiteInfo site = sim.site_info();
    EXPECT_EQ(name_view(site.imu_model), c.chip);
    // What it simulates is what the INS, told the chip, assumes.
    const InsParams p = configured(site);
    const sim::SimSettings& s = sim.settings();
    const double root_rate = std::sqrt(s.imu_rate_hz);
    EXPECT_DOUBLE_EQ(s.gyro.noise_std, p.gyro_noise_rad_s_sqrt_hz * root_rate);
    EXPECT_DOUBLE_EQ(s.accel.noise_std, p.accel_noise_m_s2_sqrt_hz * root_rate);
    EXPECT_DOUBLE_EQ(s.gyro.bias_rw, p.gyro_bias_walk_rad_s2_sqrt_hz);
    EXPECT_DOUBLE_EQ(s.accel.bias_rw, p.accel_bias_walk_m_s3_sqrt_hz);
  }
  // An explicit noise option of the simulator wins over its chip's.
  sim::SimSource sim;
  ASSERT_TRUE(sim::testing::configure(sim, "gyro_noise_density_deg_s_rthz = 0.1").is_ok());
  EXPECT_DOUBLE_EQ(sim.settings().gyro.noise_std, navmath::deg_to_rad(0.1) * std::sqrt(sim.settings().imu_rate_hz));
}

TEST(ImuNoisePresets, TheI2cAndCanSourcesNameTheirConfiguredChip) {
  imu_io::I2cSourceConfig i2c;
  ASSERT_TRUE(imu_io::parse_i2c_source_config(
      toml::parse(R"(devices = [{chip = "mpu9250", address = 0x68}, {chip = "ak8963", address = 0x0c}])"), i2c));
  SiteInfo site;
  copy_name(site.imu_model, i2c.imu_model);
  expect_preset(configured(site), *imu_noise_preset("mpu9250"));
  imu_io::CanSourceConfig can;
  ASSERT_TRUE(imu_io::parse_can_source_config(toml::parse(R"(imu_model = "itg3200-adxl345")"), can));
  copy_name(site.imu_model, can.imu_model);
  expect_preset(configured(site), *imu_noise_preset("itg3200-adxl345"));
}

TEST(ImuNoisePresets, AReplayedDataSetNamesItsChipOrNone) {
  const asl::DatasetInfo named = asl::parse_dataset_info("imu_model = \"mpu9250\"\n", "dataset.toml");
  expect_preset(configured(asl::site_info_of(named)), *imu_noise_preset("mpu9250"));
  const asl::DatasetInfo unnamed = asl::parse_dataset_info("name = \"x\"\n", "dataset.toml");
  EXPECT_EQ(name_view(asl::site_info_of(unnamed).imu_model), "");
  expect_preset(configured(asl::site_info_of(unnamed)), default_imu_noise_preset());
}

TEST(ImuNoisePresets, VibrationIsTheVehiclesAndAddsToTheChipsNoise) {
  const InsParams ground = configured(site_with("mpu9250", VehicleKind::kGround));
  EXPECT_EQ(ground.gyro_vibration_rad_s_sqrt_hz, 0.0);
  EXPECT_EQ(ground.accel_vibration_m_s2_sqrt_hz, 0.0);
  const InsParams uav = configured(site_with("mpu9250", VehicleKind::kMultirotor));
  EXPECT_GT(uav.gyro_vibration_rad_s_sqrt_hz, 5.0 * uav.gyro_noise_rad_s_sqrt_hz) << "rotors shake far beyond the chip";
  EXPECT_GT(uav.accel_vibration_m_s2_sqrt_hz, 5.0 * uav.accel_noise_m_s2_sqrt_hz);
  EXPECT_EQ(uav.gyro_noise_rad_s_sqrt_hz, imu_noise_preset("mpu9250")->gyro_noise_rad_s_sqrt_hz) << "the chip's stays its own";
  const InsParams quiet = configured(site_with("mpu9250", VehicleKind::kMultirotor), "vibration_gyro_rad_s_sqrt_hz = 0.0");
  EXPECT_EQ(quiet.gyro_vibration_rad_s_sqrt_hz, 0.0);
}

}  // namespace
}  // namespace insd::ins::testing
