#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "insd/asl/asl_streams.hpp"
#include "insd/asl/csv_table.hpp"
#include "insd/asl/nmea_log.hpp"
#include "temp_dir.hpp"

namespace insd::asl {
namespace {

using test::TempDir;

TEST(CsvTable, FindsColumnsByNameInAnyOrderWithExtraColumns) {
  TempDir d;
  const auto f = d.write("x.csv", "#timestamp [ns],extra [],b [m],a [m]\n10,9,2.5,1.5\n20,9,4.5,3.5\n");
  constexpr std::array<ColumnRequest, 2> cols{{{"a"}, {"b"}}};
  const CsvTable t = read_csv(f, cols);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.t_ns(1), 20);
  EXPECT_DOUBLE_EQ(t.at(0, 0), 1.5);
  EXPECT_DOUBLE_EQ(t.at(0, 1), 2.5);
  EXPECT_DOUBLE_EQ(t.at(1, 0), 3.5);
}

TEST(CsvTable, MalformedLineIsAnErrorNamingFileAndLine) {
  TempDir d;
  const auto f = d.write("bad.csv", "#timestamp [ns],a []\n1,2\n2,abc\n");
  constexpr std::array<ColumnRequest, 1> cols{{{"a"}}};
  try {
    (void)read_csv(f, cols);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("abc"), std::string::npos) << e.what();
  }
}

TEST(CsvTable, ReadsTheRecordersHexFlagColumns) {
  TempDir d;
  const auto f = d.write("h.csv", "#timestamp [ns],validity [hex]\n10,0x1f\n20,0x0\n30,\n");
  constexpr std::array<ColumnRequest, 1> cols{{{"validity"}}};
  const CsvTable t = read_csv(f, cols);
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_DOUBLE_EQ(t.at(0, 0), 31.0);
  EXPECT_DOUBLE_EQ(t.at(1, 0), 0.0);
  EXPECT_TRUE(std::isnan(t.at(2, 0)));
  const auto bad = d.write("hb.csv", "#timestamp [ns],validity [hex]\n10,0x1g\n");
  EXPECT_THROW((void)read_csv(bad, cols), DataError);
}

TEST(CsvTable, ShortLineIsAnError) {
  TempDir d;
  const auto f = d.write("short.csv", "#timestamp [ns],a [],b []\n1,2,3\n2,3\n");
  constexpr std::array<ColumnRequest, 1> cols{{{"a"}}};
  EXPECT_THROW((void)read_csv(f, cols), DataError);
}

TEST(CsvTable, CountsAndSkipsNanAndNonMonotonicTimestamps) {
  TempDir d;
  const auto f = d.write("t.csv", "#timestamp [ns],a []\n10,1\nnan,2\n30,3\n20,4\n30,5\n40,6\n");
  constexpr std::array<ColumnRequest, 1> cols{{{"a"}}};
  const CsvTable t = read_csv(f, cols);
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.stats().skipped_time, 3u);
  EXPECT_DOUBLE_EQ(t.at(2, 0), 6.0);
}

TEST(CsvTable, ReadLimitStopsAfterTheGivenTime) {
  TempDir d;
  const auto f = d.write("l.csv", "#timestamp [ns],a []\n100,1\n200,2\n300,3\n400,x\n");
  constexpr std::array<ColumnRequest, 1> cols{{{"a"}}};
  EXPECT_EQ(read_csv(f, cols, ReadLimit{200, false}).rows(), 2u);  // the bad row 400 is never read
  EXPECT_EQ(read_csv(f, cols, ReadLimit{200, true}).rows(), 3u);   // 200 ns after the first row
  EXPECT_THROW((void)read_csv(f, cols), DataError);
}

TEST(CsvTable, MissingRequiredColumnIsAnErrorAndOptionalIsNaN) {
  TempDir d;
  const auto f = d.write("c.csv", "#timestamp [ns],a []\n1,2\n");
  constexpr std::array<ColumnRequest, 1> req{{{"zz"}}};
  EXPECT_THROW((void)read_csv(f, req), DataError);
  constexpr std::array<ColumnRequest, 2> opt{{{"a"}, {"zz", false}}};
  const CsvTable t = read_csv(f, opt);
  EXPECT_FALSE(t.has(1));
  EXPECT_TRUE(std::isnan(t.at(0, 1)));
}

TEST(CsvTable, EmptyFieldAndNanTextAreNaN) {
  TempDir d;
  const auto f = d.write("e.csv", "#timestamp [ns],a [],b []\r\n1,,nan\r\n");
  constexpr std::array<ColumnRequest, 2> cols{{{"a"}, {"b"}}};
  const CsvTable t = read_csv(f, cols);
  ASSERT_EQ(t.rows(), 1u);
  EXPECT_TRUE(std::isnan(t.at(0, 0)));
  EXPECT_TRUE(std::isnan(t.at(0, 1)));
}

TEST(CsvTable, MissingFileIsNamed) {
  constexpr std::array<ColumnRequest, 1> cols{{{"a"}}};
  try {
    (void)read_csv("/nonexistent/imu0/data.csv", cols);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/imu0/data.csv"), std::string::npos);
  }
}

TEST(AslStreams, ReadsBroadTrialImuMagAndTruthWithNaN) {
  const auto folder = test::data_dir() / "broad" / "02_undisturbed_slow_rotation_B";
  ReadStats st;
  const auto imu = read_imu(folder, &st);
  ASSERT_EQ(imu.size(), 53240u);
  EXPECT_EQ(st.skipped_time, 0u);
  EXPECT_EQ(imu[1].t_ns, 3500000);
  EXPECT_DOUBLE_EQ(imu[0].accel_m_s2[2], 9.850261);
  EXPECT_DOUBLE_EQ(imu[1].gyro_rad_s[2], -0.005327);
  const auto mag = read_mag(folder);
  ASSERT_EQ(mag.size(), 53240u);
  EXPECT_DOUBLE_EQ(mag[0].mag_uT[1], 16.1633);
  const TruthTable truth = read_truth(folder);
  ASSERT_EQ(truth.rows.size(), 53240u);
  EXPECT_TRUE(truth.has_moving);
  EXPECT_FALSE(truth.has_velocity);
  EXPECT_TRUE(std::isnan(truth.rows[0].q[0]));
  EXPECT_FALSE(truth.rows[0].moving);
  std::size_t moving = 0;
  for (const auto& r : truth.rows) moving += r.moving ? 1 : 0;
  EXPECT_GT(moving, 1000u);
}

TEST(NmeaLog, SplitsTimestampAndSentence) {
  const auto v = split_nmea_log_line("50000000,$GPGGA,120000.000,3249.8,S*57\r");
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->t_ns, 50000000);
  EXPECT_EQ(v->sentence, "$GPGGA,120000.000,3249.8,S*57");
  EXPECT_FALSE(split_nmea_log_line("$GPGGA,1,2").has_value());
  EXPECT_FALSE(split_nmea_log_line("12a,$GPGGA").has_value());
}

TEST(NmeaLog, LineWithoutTimestampIsAnErrorNamingTheLine) {
  TempDir d;
  d.write("gnss0/nmea.log", "1,$GPGGA*00\n$GPRMC,no,time\n");
  try {
    (void)read_nmea_log(d.path());
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("nmea.log:2"), std::string::npos) << e.what();
  }
}

TEST(NmeaLog, ReadsNavDataSetAndSkipsTimeGoingBack) {
  const auto lines = read_nmea_log(test::data_dir() / "nav" / "navego_synthetic_adis16405");
  ASSERT_GT(lines.size(), 4000u);
  EXPECT_EQ(lines[0].t_ns, 50000000);
  EXPECT_EQ(lines[1].sentence.substr(0, 6), "$GPRMC");
  TempDir d;
  d.write("gnss0/nmea.log", "5,$A*00\n5,$B*00\n4,$C*00\n6,$D*00\n");
  ReadStats st;
  const auto l = read_nmea_log(d.path(), &st);
  EXPECT_EQ(l.size(), 3u);
  EXPECT_EQ(st.skipped_time, 1u);
}

}  // namespace
}  // namespace insd::asl
