// GPS_INPUT (#232), the mavlink sink's optional GPS output: encoded from common.xml's definition,
// decoded by node-mavlink to the values sent; what is unknown is flagged in ignore_flags.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/mavlink_sink/gps_input.hpp"
#include "nav_fixture.hpp"
#include "node_decoder.hpp"

namespace insd::mavlink_test {
namespace {

using mavlink_sink::gps_input_payload;

constexpr std::int64_t kNewYear2024Ns = 1'704'067'200'000'000'000;  // 2024-01-01T00:00:00Z, a Monday

NavState flying_east() {
  NavState nav = valid_nav(5'000'000'000, 0.0, 0.0, 90.0, {3.0, -4.0, 0.5}, {1.0, 2.0, 3.0});
  nav.euler_rad = {0.0, 0.0, navmath::deg_to_rad(90.0)};
  nav.lat_deg = 47.4081234567;
  nav.lon_deg = -8.5077123456;
  nav.alt_msl_m = 510.25;
  nav.pos_var_m2 = {4.0, 2.25, 9.0};
  nav.vel_var_m2_s2 = {0.01, 0.04, 0.09};
  nav.utc_ns = kNewYear2024Ns + 250'000'000;
  return nav;
}

GnssFix receiver_fix() {
  GnssFix f;
  f.hdop = 0.9f;
  f.vdop = 1.4f;
  f.satellites = 11;
  return f;
}

Decoded decoded_one(const mavlink_sink::GpsInputPayload& p) {
  const DecodeResult r = decode_with_node(encoded(p));
  EXPECT_EQ(r.summary.number("crc_errors"), 0);
  const auto found = r.named("GPS_INPUT");
  EXPECT_EQ(found.size(), 1u);
  return found.empty() ? Decoded{} : found.front();
}

TEST(GpsInput, GpsWeekAndTimeOfWeekOfUtc) {
  // GPS week 2295 began on Sunday 2023-12-31; GPS runs 18 s ahead of UTC.
  const auto t = mavlink_sink::gps_time(kNewYear2024Ns);
  EXPECT_EQ(t.week, 2295);
  EXPECT_EQ(t.week_ms, 86'418'000u);
  EXPECT_EQ(mavlink_sink::gps_time(0).week, 0);  // unknown UTC: no GPS time
}

TEST(GpsInput, DecodedByNodeMavlinkToTheValuesSent) {
  const GnssFix fix = receiver_fix();
  const NavState nav = flying_east();
  const Decoded d = decoded_one(gps_input_payload(nav, &fix, 2));
  EXPECT_EQ(d.number("compid"), 197);
  EXPECT_EQ(d.number("time_usec"), 5'000'000);
  EXPECT_EQ(d.number("gps_id"), 2);
  EXPECT_EQ(d.number("ignore_flags"), 0);  // everything known
  EXPECT_EQ(d.number("time_week"), 2295);
  EXPECT_EQ(d.number("time_week_ms"), 86'418'250);
  EXPECT_EQ(d.number("fix_type"), 3);
  EXPECT_EQ(d.number("lat"), 474081235);   // degE7, rounded
  EXPECT_EQ(d.number("lon"), -85077123);
  EXPECT_NEAR(d.number("alt"), 510.25, 1e-4);  // MSL
  EXPECT_NEAR(d.number("hdop"), 0.9, 1e-6);
  EXPECT_NEAR(d.number("vdop"), 1.4, 1e-6);
  EXPECT_EQ(d.number("vn"), 3.0);
  EXPECT_EQ(d.number("ve"), -4.0);
  EXPECT_EQ(d.number("vd"), 0.5);
  EXPECT_NEAR(d.number("speed_accuracy"), 0.3, 1e-6);  // sqrt of the largest velocity variance
  EXPECT_NEAR(d.number("horiz_accuracy"), 2.0, 1e-6);  // sqrt(max(var N, var E))
  EXPECT_NEAR(d.number("vert_accuracy"), 3.0, 1e-6);
  EXPECT_EQ(d.number("satellites_visible"), 11);
  EXPECT_EQ(d.number("yaw"), 9000);  // cdeg: east
}

TEST(GpsInput, NorthIs36000AndAFreeHeadingIsNotSent) {
  NavState nav = flying_east();
  nav.euler_rad[2] = 0.0;
  EXPECT_EQ(decoded_one(gps_input_payload(nav, nullptr, 0)).number("yaw"), 36000);
  nav.validity &= ~static_cast<std::uint32_t>(kNavHeadingValid);
  EXPECT_EQ(decoded_one(gps_input_payload(nav, nullptr, 0)).number("yaw"), 0);  // "not available"
}

TEST(GpsInput, UnknownPartsAreIgnoredNeverNaN) {
  NavState nav = flying_east();
  nav.alt_msl_m = kNaN;                      // no geoid separation known
  nav.validity &= ~static_cast<std::uint32_t>(kNavVelocityValid);
  Decoded d = decoded_one(gps_input_payload(nav, nullptr, 0));  // no receiver fix seen
  using namespace mavlink;
  EXPECT_EQ(d.number("ignore_flags"), kGpsInputIgnoreAlt | kGpsInputIgnoreVerticalAccuracy | kGpsInputIgnoreVelHoriz |
                                          kGpsInputIgnoreVelVert | kGpsInputIgnoreSpeedAccuracy | kGpsInputIgnoreHdop |
                                          kGpsInputIgnoreVdop);
  EXPECT_EQ(d.number("fix_type"), 2);  // 2D without the altitude
  EXPECT_EQ(d.number("satellites_visible"), 0);
  for (const char* field : {"alt", "vn", "speed_accuracy", "vert_accuracy"}) EXPECT_EQ(d.number(field), 0.0) << field;
  EXPECT_EQ(d.number("hdop"), 65535.0);  // common.xml's "unknown", for a receiver that reads no flags
  EXPECT_EQ(d.number("vdop"), 65535.0);

  nav.validity &= ~static_cast<std::uint32_t>(kNavPositionValid);  // no position: no fix
  d = decoded_one(gps_input_payload(nav, nullptr, 0));
  EXPECT_EQ(d.number("fix_type"), 1);  // NO_FIX; 0 is ArduPilot's NO_GPS
  EXPECT_EQ(d.number("lat"), 0);
  EXPECT_NE(static_cast<int>(d.number("ignore_flags")) & kGpsInputIgnoreHorizontalAccuracy, 0);
}

}  // namespace
}  // namespace insd::mavlink_test
