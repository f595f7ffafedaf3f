// FixAssembler: epochs, timeouts, all-or-nothing updates, time and date handling, counters.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/nmea/mtk.hpp"

namespace insd::nmea {
namespace {

// A sentence with its checksum computed (the tests write bodies, not checksums).
std::string s(std::string_view body) {
  std::string c = nmea_command(body);
  return c.substr(0, c.size() - 2);  // without CR LF
}

constexpr std::int64_t kMs = 1'000'000;

TEST(FixAssembler, GroupsSentencesOfOneTimeIntoOneFixStampedAtItsFirstSentence) {
  FixAssembler a;
  EXPECT_FALSE(a.feed(s("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 10 * kMs));
  EXPECT_FALSE(a.feed(s("GPGSA,A,3,04,05,,09,12,,,24,,,,,2.5,1.3,2.1"), 11 * kMs));
  EXPECT_FALSE(a.feed(s("GPRMC,120000.00,A,4807.038,N,01131.000,E,10.0,054.7,010324,,,A"), 12 * kMs));
  auto f = a.feed(s("GPGGA,120001.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 1010 * kMs);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->t_ns, 10 * kMs);
  EXPECT_EQ(f->fix_type, FixType::k3D);
  EXPECT_NEAR(f->lat_deg, 48.1173, 1e-12);
  EXPECT_NEAR(f->lon_deg, 11.0 + 31.0 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(f->alt_msl_m, 545.4);
  EXPECT_DOUBLE_EQ(f->alt_hae_m, 545.4 + 46.9);
  EXPECT_DOUBLE_EQ(f->speed_m_s, 10.0 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(f->course_deg, 54.7);
  EXPECT_FLOAT_EQ(f->pdop, 2.5f);
  EXPECT_FLOAT_EQ(f->hdop, 0.9f);  // GGA's HDOP
  EXPECT_FLOAT_EQ(f->vdop, 2.1f);
  EXPECT_EQ(f->satellites, 8);
  EXPECT_EQ(f->gga_quality, 1);
  EXPECT_EQ(f->utc_ns, days_from_civil(2024, 3, 1) * kNsPerDay + 12LL * 3600 * kNsPerSecond);
  EXPECT_EQ(f->flags & (kGnssHasUtcDate | kGnssHasVelocity), kGnssHasUtcDate | kGnssHasVelocity);
  EXPECT_EQ(a.counters().accepted, 4u);
}

// u-blox PUBX,00 (the pynmea2 vector's sentence): the one NMEA-framed source of a vertical velocity.
constexpr const char* kPubx00 =
    "$PUBX,00,074440.00,4703.74203,N,00736.82976,E,576.991,D3,2.0,2.0,0.091,0.00,-0.032,,0.76,1.05,"
    "0.65,14,0,0*70";

TEST(PubxPosition, DecodesEveryFieldOfTheUbloxPositionSentence) {
  Message m;
  ASSERT_EQ(parse_message(kPubx00, ParseOptions{}, m), Reject::kNone);
  ASSERT_EQ(m.type, MessageType::kPubxPosition);
  const auto& p = std::get<PubxPosition>(m.data);
  ASSERT_TRUE(p.time);
  EXPECT_EQ(p.time->ns_of_day(), (7LL * 3600 + 44 * 60 + 40) * kNsPerSecond);
  EXPECT_NEAR(p.lat_deg, 47.0 + 3.74203 / 60.0, 1e-12);
  EXPECT_NEAR(p.lon_deg, 7.0 + 36.82976 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.alt_hae_m, 576.991);
  EXPECT_TRUE(p.valid());
  EXPECT_TRUE(p.three_d());
  EXPECT_TRUE(p.differential());
  EXPECT_DOUBLE_EQ(p.h_acc_m, 2.0);
  EXPECT_DOUBLE_EQ(p.v_acc_m, 2.0);
  EXPECT_DOUBLE_EQ(p.speed_kmh, 0.091);
  EXPECT_DOUBLE_EQ(p.course_deg, 0.0);
  EXPECT_DOUBLE_EQ(p.vel_down_m_s, -0.032);
  EXPECT_TRUE(std::isnan(p.diff_age_s));
  EXPECT_DOUBLE_EQ(p.hdop, 0.76);
  EXPECT_DOUBLE_EQ(p.vdop, 1.05);
  EXPECT_DOUBLE_EQ(p.tdop, 0.65);
  EXPECT_EQ(p.satellites, 14);
}

TEST(PubxPosition, MalformedOrUnknownStatusIsRejectedAndOtherPubxMessagesStayUndecoded) {
  Message m;
  // Unknown navigation status, a field missing, a non-number vertical velocity.
  EXPECT_EQ(parse_message(s("PUBX,00,074440.00,4703.74203,N,00736.82976,E,576.991,X3,2.0,2.0,0.091,0.00,"
                            "-0.032,,0.76,1.05,0.65,14,0,0"), ParseOptions{}, m), Reject::kSyntax);
  EXPECT_EQ(parse_message(s("PUBX,00,074440.00,4703.74203,N,00736.82976,E,576.991,G3,2.0,2.0,0.091,0.00,"
                            "-0.032,,0.76,1.05,0.65,14,0"), ParseOptions{}, m), Reject::kSyntax);
  EXPECT_EQ(parse_message(s("PUBX,00,074440.00,4703.74203,N,00736.82976,E,576.991,G3,2.0,2.0,0.091,0.00,"
                            "-0.0x2,,0.76,1.05,0.65,14,0,0"), ParseOptions{}, m), Reject::kSyntax);
  ASSERT_EQ(parse_message(s("PUBX,04,073824.00,131014,113903.99,1814,16,495176,342.504,21"), ParseOptions{}, m),
            Reject::kNone);
  EXPECT_EQ(m.type, MessageType::kProprietary);
}

TEST(FixAssembler, PubxPositionAddsTheVerticalVelocityToTheEpochsFix) {
  FixAssembler a;
  // GGA + RMC + PUBX,00 of one epoch: position from GGA, vertical velocity from PUBX.
  a.feed(s("GPGGA,074440.00,4703.74203,N,00736.82976,E,2,14,0.76,528.9,M,48.1,M,,"), 0);
  a.feed(s("GPRMC,074440.00,A,4703.74203,N,00736.82976,E,0.049,0.00,131014,,,D"), kMs);
  a.feed(kPubx00, 2 * kMs);
  auto f = a.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::k3D);
  EXPECT_DOUBLE_EQ(f->alt_msl_m, 528.9);
  EXPECT_DOUBLE_EQ(f->alt_hae_m, 528.9 + 48.1);  // GGA's, not PUBX's
  EXPECT_DOUBLE_EQ(f->speed_m_s, 0.049 * 1852.0 / 3600.0);  // RMC's
  EXPECT_TRUE(f->flags & kGnssHasVerticalVelocity);
  EXPECT_DOUBLE_EQ(f->vel_down_m_s, -0.032);
  EXPECT_FLOAT_EQ(f->vdop, 1.05f);  // no GSA: PUBX's VDOP

  // PUBX,00 alone is a complete fix: ellipsoidal altitude, km/h speed, its DOPs and satellites.
  FixAssembler b;
  b.feed(kPubx00, 0);
  f = b.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::k3D);
  EXPECT_TRUE(f->flags & kGnssDifferential);
  EXPECT_DOUBLE_EQ(f->alt_hae_m, 576.991);
  EXPECT_TRUE(std::isnan(f->alt_msl_m));
  EXPECT_DOUBLE_EQ(f->speed_m_s, 0.091 / 3.6);
  EXPECT_TRUE(f->flags & kGnssHasVelocity);
  EXPECT_DOUBLE_EQ(f->vel_down_m_s, -0.032);
  EXPECT_FLOAT_EQ(f->hdop, 0.76f);
  EXPECT_EQ(f->satellites, 14);

  // "NF" (no fix): the receiver is alive, but there is no position and no velocity.
  FixAssembler c;
  c.feed(s("PUBX,00,074441.00,,,,,0.000,NF,5300000,3750000,0.000,0.00,0.000,,99.99,99.99,99.99,0,0,0"), 0);
  f = c.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::kNone);
  EXPECT_FALSE(f->flags & kGnssHasVerticalVelocity);
  EXPECT_TRUE(std::isnan(f->vel_down_m_s));
}

TEST(FixAssembler, ClosesAnEpochAfterTheTimeoutOfSilence) {
  FixAssembler a;
  a.feed(s("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,,010324,,,A"), 0);
  EXPECT_FALSE(a.poll(150 * kMs));
  auto f = a.poll(151 * kMs);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::k2D);
  EXPECT_FALSE(f->flags & kGnssHasVelocity);  // speed without course
  EXPECT_FALSE(a.poll(10'000 * kMs, true));   // nothing left open
}

TEST(FixAssembler, RejectsChecksumMismatchAndCountsIt) {
  FixAssembler a;
  EXPECT_FALSE(a.feed("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48", 0));
  EXPECT_EQ(a.counters()[Reject::kChecksumMismatch], 1u);
  EXPECT_FALSE(a.poll(0, true));  // it opened no epoch
}

TEST(FixAssembler, AcceptsSentencesWithoutChecksumOnlyWhenNotRequired) {
  const std::string gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
  FixAssembler strict;
  strict.feed(gga, 0);
  EXPECT_EQ(strict.counters()[Reject::kChecksumMissing], 1u);
  FixAssembler lenient(FixAssembler::Options{.require_checksum = false});
  lenient.feed(gga, 0);
  EXPECT_EQ(lenient.counters().accepted, 1u);
  ASSERT_TRUE(lenient.poll(0, true));
}

TEST(FixAssembler, ASentenceThatFailsHalfWayChangesNothing) {
  FixAssembler a;
  a.feed(s("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0);
  // Same epoch, valid position first, then a malformed altitude: the whole sentence is dropped.
  a.feed(s("GPGGA,120000.00,1000.000,N,01000.000,E,1,08,0.9,5x5.4,M,46.9,M,,"), kMs);
  // A malformed sentence with a new time must not close the epoch either.
  a.feed(s("GPRMC,120001.00,A,4807.038,N,01131.000,E,abc,054.7,010324,,,A"), 2 * kMs);
  EXPECT_EQ(a.counters()[Reject::kSyntax], 2u);
  auto f = a.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->lat_deg, 48.1173, 1e-12);
  EXPECT_DOUBLE_EQ(f->alt_msl_m, 545.4);
}

TEST(FixAssembler, GgaWithoutDateRollsOverMidnight) {
  FixAssembler a;
  a.feed(s("GPRMC,235959.50,A,4807.038,N,01131.000,E,0.0,0.0,311224,,,A"), 0);
  auto f1 = a.feed(s("GPGGA,000000.50,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 1000 * kMs);
  auto f2 = a.poll(0, true);
  ASSERT_TRUE(f1 && f2);
  EXPECT_EQ(f1->utc_ns, days_from_civil(2024, 12, 31) * kNsPerDay + (86399LL * kNsPerSecond + 500 * kMs));
  EXPECT_EQ(f2->utc_ns, days_from_civil(2025, 1, 1) * kNsPerDay + 500 * kMs);
  EXPECT_TRUE(f2->flags & kGnssHasUtcDate);
}

TEST(FixAssembler, GgaWithoutAnyDateGivesTimeOfDayOnly) {
  FixAssembler a;
  a.feed(s("GPGGA,123519.25,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0);
  auto f = a.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utc_ns, (12 * 3600 + 35 * 60 + 19) * kNsPerSecond + 250 * kMs);
  EXPECT_FALSE(f->flags & kGnssHasUtcDate);
}

// Dates before 2019 would be moved by the week-rollover correction: these tests turn it off.
FixAssembler::Options without_rollover_correction() {
  FixAssembler::Options o;
  o.rollover_pivot_utc_ns = 0;
  return o;
}

TEST(FixAssembler, LeapSecondSixtyIsItsOwnEpoch) {
  FixAssembler a(without_rollover_correction());
  a.feed(s("GPRMC,235959.00,A,4807.038,N,01131.000,E,0.0,0.0,311216,,,A"), 0);
  auto f59 = a.feed(s("GPRMC,235960.00,A,4807.038,N,01131.000,E,0.0,0.0,311216,,,A"), 1000 * kMs);
  auto f60 = a.feed(s("GPRMC,000000.00,A,4807.038,N,01131.000,E,0.0,0.0,010117,,,A"), 2000 * kMs);
  auto f00 = a.poll(0, true);
  ASSERT_TRUE(f59 && f60 && f00);
  const std::int64_t new_year = days_from_civil(2017, 1, 1) * kNsPerDay;
  EXPECT_EQ(f59->utc_ns, new_year - kNsPerSecond);
  // POSIX time has no 23:59:60: the leap second reads as the following midnight, like timegm().
  EXPECT_EQ(f60->utc_ns, new_year);
  EXPECT_EQ(f00->utc_ns, new_year);
}

// civil_from_days (the recorder's RMC date, insd-nmea's ISO time) inverts days_from_civil.
TEST(CivilDates, CivilFromDaysInvertsDaysFromCivil) {
  for (std::int64_t days = -800'000; days <= 800'000; days += 37) {
    const CivilDate d = civil_from_days(days);
    ASSERT_EQ(days_from_civil(d.year, d.month, d.day), days) << d.year << "-" << d.month << "-" << d.day;
  }
  const CivilDate leap = civil_from_days(days_from_civil(2024, 2, 29));
  EXPECT_EQ(leap.year, 2024);
  EXPECT_EQ(leap.month, 2);
  EXPECT_EQ(leap.day, 29);
  const CivilDate epoch = civil_from_days(0);
  EXPECT_EQ(epoch.year * 10000 + epoch.month * 100 + epoch.day, 19700101);
}

TEST(FixAssembler, TwoDigitYearsAndTheWeekRollover) {
  FixAssembler::Options off;
  off.rollover_pivot_utc_ns = 0;
  FixAssembler plain(off);
  plain.feed(s("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,0.0,130998,,,A"), 0);
  auto f = plain.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utc_ns / kNsPerDay, days_from_civil(1998, 9, 13));
  // The default pivot moves a pre-2019 date (a receiver that lost its 1024-week era) forward.
  FixAssembler corrected;
  corrected.feed(s("GPRMC,000231.42,A,4829.0005,N,00022.0016,E,0.16,212.28,220899,,,A"), 0);
  f = corrected.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utc_ns / kNsPerDay, days_from_civil(2019, 4, 7));
  corrected.feed(s("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,0.0,010324,,,A"), kNsPerDay);
  f = corrected.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utc_ns / kNsPerDay, days_from_civil(2024, 3, 1));  // current dates untouched
}

TEST(FixAssembler, ZdaGivesTheDateToAGgaEpoch) {
  FixAssembler a(without_rollover_correction());
  a.feed(s("GNGGA,160012.71,4807.038,N,01131.000,E,2,12,0.7,545.4,M,46.9,M,1.0,0123"), 0);
  a.feed(s("GNZDA,160012.71,11,03,2004,-1,00"), kMs);
  auto f = a.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utc_ns, days_from_civil(2004, 3, 11) * kNsPerDay + (16LL * 3600 + 12) * kNsPerSecond + 710 * kMs);
  EXPECT_TRUE(f->flags & kGnssDifferential);
}

TEST(FixAssembler, Nmea410FieldsAreReadWhereTheyBelong) {
  FixAssembler a;
  // GN receiver: one GSA per constellation with its system id, GSV with a signal id, RMC with
  // navigational status. None of the extra fields may be taken for a DOP or a satellite.
  a.feed(s("GNRMC,120000.00,A,4807.038,N,01131.000,E,1.0,90.0,010324,,,A,S"), 0);
  a.feed(s("GNGSA,A,3,01,02,03,04,,,,,,,,,1.8,1.0,1.5,1"), kMs);
  a.feed(s("GNGSA,A,3,65,66,67,,,,,,,,,,1.8,1.0,1.5,2"), 2 * kMs);
  a.feed(s("GLGSV,1,1,03,65,12,345,23.5,66,45,123,34.2,67,78,234,41.0,1"), 3 * kMs);
  auto f = a.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::k3D);  // GSA says 3D, no GGA
  EXPECT_EQ(f->satellites, 7);
  EXPECT_FLOAT_EQ(f->pdop, 1.8f);
  EXPECT_FLOAT_EQ(f->hdop, 1.0f);
  EXPECT_FLOAT_EQ(f->vdop, 1.5f);
  EXPECT_EQ(a.counters().total_rejected(), 0u);

  FixAssembler unsafe;
  unsafe.feed(s("GNRMC,120000.00,A,4807.038,N,01131.000,E,1.0,90.0,010324,,,A,V"), 0);
  f = unsafe.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::kNone);  // nav status V: not valid for navigation
  EXPECT_TRUE(std::isnan(f->lat_deg));
}

TEST(FixAssembler, GnsFromEveryConstellationTalker) {
  for (const char* talker : {"GP", "GN", "GL", "GA", "GB", "BD"}) {
    FixAssembler a;
    a.feed(s(std::string(talker) + "GNS,120000.00,4807.038,S,01131.000,W,ANDA,14,0.8,545.4,46.9,,,S"), 0);
    auto f = a.poll(0, true);
    ASSERT_TRUE(f) << talker;
    EXPECT_EQ(f->fix_type, FixType::k3D) << talker;
    EXPECT_NEAR(f->lat_deg, -48.1173, 1e-12);
    EXPECT_NEAR(f->lon_deg, -(11.0 + 31.0 / 60.0), 1e-12);
    EXPECT_TRUE(f->flags & kGnssDifferential);
    EXPECT_EQ(f->satellites, 14);
  }
}

TEST(FixAssembler, VelocityFromVtgWhenRmcIsAbsent) {
  FixAssembler a;
  a.feed(s("GPGLL,4807.038,N,01131.000,E,120000.00,A,A"), 0);
  a.feed(s("GPVTG,188.36,T,,M,,N,36.0,K,A"), kMs);
  auto f = a.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::k2D);
  EXPECT_DOUBLE_EQ(f->speed_m_s, 10.0);
  EXPECT_DOUBLE_EQ(f->course_deg, 188.36);
}

TEST(FixAssembler, CountsUnsupportedAndProprietarySentencesWithoutCallingThemMalformed) {
  FixAssembler a;
  a.feed("$GPGST,024603.00,3.2,6.6,4.7,47.3,5.8,5.6,22.0*58", 0);
  a.feed("$PMTK001,220,3*30", 0);
  a.feed(s("QZGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0);  // talker not used
  a.feed(s("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") + std::string(60, ' '), 0);
  EXPECT_EQ(a.counters()[Reject::kUnsupported], 3u);
  EXPECT_EQ(a.counters()[Reject::kTooLong], 1u);
  EXPECT_EQ(a.counters().malformed(), 1u);
}

TEST(FixAssembler, DropsLateSentencesOfAClosedEpoch) {
  FixAssembler a;
  a.feed(s("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0);
  ASSERT_TRUE(a.poll(200 * kMs));
  EXPECT_FALSE(a.feed(s("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,0.0,010324,,,A"), 210 * kMs));
  EXPECT_EQ(a.counters().late, 1u);
  EXPECT_FALSE(a.poll(0, true));
}

TEST(FixAssembler, NoFixEpochIsReportedWithoutAPosition) {
  FixAssembler a;
  a.feed("$GPGGA,001901.00,,,,,0,00,99.99,,,,,,*6F", 0);
  auto f = a.poll(0, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->fix_type, FixType::kNone);
  EXPECT_TRUE(std::isnan(f->lat_deg));
  EXPECT_FLOAT_EQ(f->hdop, 99.99f);
}

}  // namespace
}  // namespace insd::nmea
