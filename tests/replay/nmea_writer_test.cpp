#include <gtest/gtest.h>

#include <cmath>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/recorder/nmea_writer.hpp"

namespace insd::recorder {
namespace {

GnssFix southern_fix() {
  GnssFix f;
  f.t_ns = 5'000'000'000;
  f.utc_ns = 1709294400LL * 1'000'000'000 + 250'000'000;  // 2024-03-01 12:00:00.250
  f.lat_deg = -32.8307741234;
  f.lon_deg = -68.7927829876;
  f.alt_msl_m = 707.42;
  f.alt_hae_m = 707.42 + 12.5;
  f.speed_m_s = 3.25;
  f.course_deg = 97.95;
  f.hdop = 0.9f;
  f.fix_type = FixType::k3D;
  f.gga_quality = 1;
  f.satellites = 9;
  f.flags = kGnssHasVelocity | kGnssHasUtcDate;
  return f;
}

std::optional<GnssFix> parse_back(const GnssFix& f) {
  nmea::FixAssembler a;
  EXPECT_FALSE(a.feed(gga_sentence(f), f.t_ns).has_value());
  EXPECT_FALSE(a.feed(rmc_sentence(f), f.t_ns).has_value());
  EXPECT_EQ(a.counters().malformed(), 0u) << gga_sentence(f) << "\n" << rmc_sentence(f);
  return a.poll(f.t_ns, true);
}

TEST(NmeaWriter, ChecksumIsTheXorOfTheBody) {
  // The classic example sentence from the NMEA references.
  EXPECT_EQ(with_checksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
            "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47");
}

TEST(NmeaWriter, GgaAndRmcReadBackThroughTheParser) {
  const GnssFix f = southern_fix();
  EXPECT_EQ(gga_sentence(f).substr(0, 17), "$GPGGA,120000.250");
  const std::optional<GnssFix> g = parse_back(f);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->fix_type, FixType::k3D);
  EXPECT_NEAR(g->lat_deg, f.lat_deg, 1e-9);  // 7 decimals of minutes
  EXPECT_NEAR(g->lon_deg, f.lon_deg, 1e-9);
  EXPECT_DOUBLE_EQ(g->alt_msl_m, f.alt_msl_m);
  EXPECT_NEAR(g->alt_hae_m, f.alt_hae_m, 1e-9);
  EXPECT_NEAR(g->speed_m_s, f.speed_m_s, 1e-12);
  EXPECT_DOUBLE_EQ(g->course_deg, f.course_deg);
  EXPECT_EQ(g->utc_ns, f.utc_ns);
  EXPECT_NE(g->flags & kGnssHasUtcDate, 0);
  EXPECT_EQ(g->satellites, 9);
  EXPECT_FLOAT_EQ(g->hdop, 0.9f);
}

TEST(NmeaWriter, AVerticalVelocityTravelsInAPubxPositionBesideGgaAndRmc) {
  GnssFix f = southern_fix();
  f.vel_down_m_s = -0.75;
  f.vdop = 1.4f;
  f.flags |= kGnssHasVerticalVelocity;
  nmea::FixAssembler a;
  a.feed(gga_sentence(f), f.t_ns);
  a.feed(rmc_sentence(f), f.t_ns);
  a.feed(pubx_position_sentence(f), f.t_ns);
  EXPECT_EQ(a.counters().malformed(), 0u) << pubx_position_sentence(f);
  const std::optional<GnssFix> g = a.poll(f.t_ns, true);
  ASSERT_TRUE(g.has_value());
  EXPECT_NE(g->flags & kGnssHasVerticalVelocity, 0);
  EXPECT_DOUBLE_EQ(g->vel_down_m_s, -0.75);
  EXPECT_NEAR(g->alt_hae_m, f.alt_hae_m, 1e-9);  // GGA's, unchanged by the PUBX
  EXPECT_FLOAT_EQ(g->vdop, 1.4f);

  // PUBX,00 alone carries the whole fix too.
  nmea::FixAssembler b;
  b.feed(pubx_position_sentence(f), f.t_ns);
  const std::optional<GnssFix> h = b.poll(f.t_ns, true);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->fix_type, FixType::k3D);
  EXPECT_NEAR(h->lat_deg, f.lat_deg, 1e-9);
  EXPECT_NEAR(h->alt_hae_m, f.alt_hae_m, 1e-9);
  EXPECT_NEAR(h->speed_m_s, f.speed_m_s, 1e-12);
  EXPECT_DOUBLE_EQ(h->vel_down_m_s, -0.75);
}

TEST(NmeaWriter, NoFixIsWrittenAsInvalidAndReadBackAsNoFix) {
  GnssFix f = southern_fix();
  f.fix_type = FixType::kNone;
  f.lat_deg = f.lon_deg = kNaN;
  const std::optional<GnssFix> g = parse_back(f);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->fix_type, FixType::kNone);
  EXPECT_TRUE(std::isnan(g->lat_deg));
}

TEST(NmeaWriter, MinutesThatRoundToSixtyCarryIntoDegrees) {
  GnssFix f = southern_fix();
  f.lat_deg = 45.99999999999;
  f.lon_deg = 7.0;
  const std::string gga = gga_sentence(f);
  EXPECT_NE(gga.find(",4600.0000000,N,"), std::string::npos) << gga;
  EXPECT_NE(gga.find(",00700.0000000,E,"), std::string::npos) << gga;
}

}  // namespace
}  // namespace insd::recorder
