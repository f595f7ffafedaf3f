#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "insd/asl/dataset_info.hpp"
#include "temp_dir.hpp"

namespace insd::asl {
namespace {

TEST(DatasetInfo, ReadsBroadFramesAndMetric) {
  const DatasetInfo i = read_dataset_info(test::data_dir() / "broad" / "06_undisturbed_fast_rotation_A");
  EXPECT_TRUE(i.present);
  EXPECT_EQ(i.name, "broad/06_undisturbed_fast_rotation_A");
  EXPECT_EQ(i.body_frame, BodyFrame::kSensor);
  EXPECT_EQ(i.world_frame, WorldFrame::kEnu);
  EXPECT_EQ(i.truth, TruthKind::kOrientation);
  EXPECT_EQ(i.metric, "broad");
  EXPECT_NEAR(i.imu_rate_hz, 285.714286, 1e-9);
  EXPECT_FALSE(i.has_origin());
}

TEST(DatasetInfo, ReadsNavigationOriginFieldDeclinationAndUtcStart) {
  const DatasetInfo i = read_dataset_info(test::data_dir() / "nav" / "gnss_ins_sim_mid_accuracy");
  EXPECT_EQ(i.body_frame, BodyFrame::kFrd);
  EXPECT_EQ(i.world_frame, WorldFrame::kNed);
  EXPECT_EQ(i.truth, TruthKind::kNavigation);
  EXPECT_EQ(i.metric, "navigation");
  EXPECT_DOUBLE_EQ(i.origin_lat_deg, 32.0);
  EXPECT_DOUBLE_EQ(i.origin_lon_deg, 120.0);
  EXPECT_DOUBLE_EQ(i.magnetic_field_uT[2], 37.9427);
  EXPECT_DOUBLE_EQ(i.magnetic_declination_deg, -6.544);
  EXPECT_EQ(i.gnss_utc_start_ns, 1709294400LL * 1000000000LL);  // date -u -d 2024-03-01T12:00:00Z +%s
}

TEST(DatasetInfo, ACarDriveDeclaresItsVehicleAndTheSiteCarriesIt) {
  const DatasetInfo car = read_dataset_info(test::data_dir() / "nav" / "navego_synthetic_adis16405");
  EXPECT_EQ(car.vehicle, VehicleKind::kGround);
  EXPECT_EQ(site_info_of(car).vehicle, VehicleKind::kGround);
  // BROAD says nothing: a hand-held sensor is generic.
  EXPECT_EQ(read_dataset_info(test::data_dir() / "broad" / "06_undisturbed_fast_rotation_A").vehicle,
            VehicleKind::kGeneric);
  EXPECT_EQ(parse_dataset_info("vehicle = \"multirotor\"\n", "x.toml").vehicle, VehicleKind::kMultirotor);
}

TEST(DatasetInfo, TheImuModelReachesTheSiteTruncatedToItsField) {
  EXPECT_STREQ(site_info_of(parse_dataset_info("imu_model = \"itg3200-adxl345\"\n", "x.toml")).imu_model,
               "itg3200-adxl345");
  EXPECT_STREQ(site_info_of(parse_dataset_info("name = \"x\"\n", "x.toml")).imu_model, "");
  const SiteInfo site = site_info_of(parse_dataset_info("imu_model = \"" + std::string(40, 'a') + "\"\n", "x.toml"));
  EXPECT_EQ(std::string(site.imu_model), std::string(sizeof site.imu_model - 1, 'a'));
}

TEST(DatasetInfo, AnUnknownVehicleIsAnErrorNamingKeyAndLine) {
  try {
    (void)parse_dataset_info("name = \"x\"\nvehicle = \"boat\"\n", "ds/dataset.toml");
    FAIL();
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ds/dataset.toml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("vehicle"), std::string::npos) << m;
  }
}

TEST(DatasetInfo, MissingFileGivesDefaultsButMissingFolderIsAnError) {
  test::TempDir d;
  const DatasetInfo i = read_dataset_info(d.path());
  EXPECT_FALSE(i.present);
  EXPECT_EQ(i.body_frame, BodyFrame::kFrd);
  EXPECT_THROW((void)read_dataset_info(d.path() / "nope"), DataError);
}

TEST(DatasetInfo, UnknownBodyFrameIsAnErrorNamingKeyAndLine) {
  try {
    (void)parse_dataset_info("name = \"x\"\nbody_frame = \"XYZ\"\n", "ds/dataset.toml");
    FAIL();
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ds/dataset.toml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("body_frame"), std::string::npos) << m;
  }
}

TEST(DatasetInfo, TomlSyntaxErrorIsADataError) {
  EXPECT_THROW((void)parse_dataset_info("name = \n", "x.toml"), DataError);
}

TEST(DatasetInfo, SiteInfoConvertsAnEnuFieldToNed) {
  const DatasetInfo i = parse_dataset_info(
      "world_frame = \"ENU\"\nmagnetic_field_uT = [1.0, 20.0, -40.0]\nmagnetic_declination_deg = 90\n"
      "[origin]\nlat_deg = 10\nlon_deg = 20\n",
      "x.toml");
  const SiteInfo s = site_info_of(i);
  EXPECT_DOUBLE_EQ(s.field_ned_uT[0], 20.0);
  EXPECT_DOUBLE_EQ(s.field_ned_uT[1], 1.0);
  EXPECT_DOUBLE_EQ(s.field_ned_uT[2], 40.0);
  EXPECT_NEAR(s.declination_rad, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.origin_lat_deg, 10.0);
  EXPECT_DOUBLE_EQ(s.origin_alt_m, 0.0);
}

TEST(DatasetInfo, ParsesUtcWithFraction) {
  EXPECT_EQ(parse_utc_iso8601("1970-01-02T00:00:01.5Z", "x"), 86401500000000LL);
  EXPECT_THROW((void)parse_utc_iso8601("2024-13-01T00:00:00Z", "x"), DataError);
  EXPECT_THROW((void)parse_utc_iso8601("yesterday", "x"), DataError);
}

}  // namespace
}  // namespace insd::asl
