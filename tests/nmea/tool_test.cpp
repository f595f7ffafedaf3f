// insd-nmea, run as a program: its TPV lines must read like gpsd's own for the same capture.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace insd::nmea {
namespace {

std::string tool() {
  const char* bin = std::getenv("INSD_BIN_DIR");
  if (bin == nullptr) throw std::runtime_error("INSD_BIN_DIR is not set (run through ctest)");
  // Cross builds run the arm64 tool behind the emulator ctest names (INSD_TEST_EXEC_WRAPPER).
  const char* wrapper = std::getenv("INSD_TEST_EXEC_WRAPPER");
  return (wrapper != nullptr ? std::string(wrapper) + " " : std::string()) + bin + "/insd-nmea";
}

// Runs a shell command line and returns its output lines.
std::vector<std::string> run_shell(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("cannot run insd-nmea");
  std::vector<std::string> lines;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) {
    std::string l(buf);
    if (!l.empty() && l.back() == '\n') l.pop_back();
    lines.push_back(l);
  }
  EXPECT_EQ(pclose(p), 0);
  return lines;
}

std::string member(const std::string& j, const std::string& key) { return testing::json_member(j, key); }

// insd-nmea's TPV lines, one per epoch, against gpsd's complete fix of each epoch.
void expect_gpsd_fixes(const std::vector<std::string>& out, const std::vector<std::string>& gpsd) {
  ASSERT_EQ(out.size(), gpsd.size() + 1);
  for (std::size_t i = 0; i < gpsd.size(); ++i) {
    EXPECT_EQ(member(out[i], "class"), "\"TPV\"");
    for (const char* k : {"mode", "time", "lat", "lon", "altHAE", "altMSL", "speed", "track"}) {
      EXPECT_EQ(member(out[i], k), member(gpsd[i], k)) << "fix " << i << " field " << k;
    }
  }
}

TEST(InsdNmeaTool, PrintsGpsdTpvFieldsWithGpsdValuesForAReceiverCapture) {
  const std::string base = testing::data_dir() + "/nmea/gpsd/mtk-3329.log";
  const auto out = run_shell(tool() + " " + base);
  const auto gpsd = testing::gpsd_rmc_tpvs(base);
  ASSERT_EQ(gpsd.size(), 5u);
  expect_gpsd_fixes(out, gpsd);
  // The summary: the two PMTK replies are valid but unused.
  EXPECT_EQ(member(out.back(), "class"), "\"SUMMARY\"");
  EXPECT_EQ(member(out.back(), "fixes"), "5");
  EXPECT_EQ(member(out.back(), "unsupported"), "2");
  EXPECT_EQ(member(out.back(), "checksum_mismatch"), "0");
  EXPECT_EQ(member(out.back(), "skipped_bytes"), "0");
}

TEST(InsdNmeaTool, SkipsAndCountsASpaceBeforeAnRmcsDollarAsGpsdDoes) {
  // The field receiver's capture: " $GPRMC,..." for the second epoch. gpsd decodes it; so must
  // insd-nmea, with that epoch's speed and course, and say it skipped one byte.
  const std::string base = testing::data_dir() + "/nmea/gpsd/mtk-3329.log";
  testing::TempFile capture(testing::with_space_before_rmc(base, 1));
  ASSERT_EQ(testing::read_lines(capture.path())[8].substr(0, 8), " $GPRMC,");
  const auto out = run_shell(tool() + " " + capture.path());
  const auto gpsd = testing::gpsd_rmc_tpvs(base);
  expect_gpsd_fixes(out, gpsd);
  EXPECT_EQ(member(out[1], "speed"), "0.118");
  EXPECT_EQ(member(out[1], "track"), "30.6800");
  EXPECT_EQ(member(out.back(), "fixes"), "5");
  EXPECT_EQ(member(out.back(), "skipped_bytes"), "1");
  EXPECT_EQ(member(out.back(), "skipped_runs"), "1");
  EXPECT_EQ(member(out.back(), "syntax"), "0");
  EXPECT_EQ(member(out.back(), "garbage"), "0");
}

TEST(InsdNmeaTool, ReadsTimestampedLogsFromStdinAndSummarisesRejectsByReason) {
  const std::string log = testing::data_dir() + "/nav/navego_synthetic_adis16405/gnss0/nmea.log";
  // 20 lines = 10 epochs, plus a corrupted copy of the first sentence.
  const auto out = run_shell("(head -20 '" + log + "'; echo '999999999999,$GPGGA,1*00') | " + tool() + " -");
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(member(out.back(), "fixes"), "10");
  EXPECT_EQ(member(out.back(), "checksum_mismatch"), "1");
  EXPECT_EQ(member(out.front(), "time"), "\"2024-03-01T12:00:00.000Z\"");
}

TEST(InsdNmeaTool, PrintsGpsdsClimbUpPositiveFromAUbloxVerticalVelocity) {
  // pynmea2's PUBX,00 vector: vVel -0.032 m/s (down-positive) is a 0.032 m/s climb.
  const std::string pubx =
      "$PUBX,00,074440.00,4703.74203,N,00736.82976,E,576.991,D3,2.0,2.0,0.091,0.00,-0.032,,0.76,1.05,"
      "0.65,14,0,0*70";
  const auto out = run_shell("echo '" + pubx + "' | " + tool() + " -");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(member(out[0], "mode"), "3");
  EXPECT_EQ(member(out[0], "altHAE"), "576.991");
  EXPECT_EQ(member(out[0], "climb"), "0.032");
  EXPECT_EQ(member(out.back(), "fixes"), "1");
  EXPECT_EQ(member(out.back(), "unsupported"), "0");
}

TEST(InsdNmeaTool, FailsClearlyOnAMissingFile) {
  const int rc = std::system((tool() + " /nonexistent/capture.log 2>/dev/null").c_str());
  EXPECT_NE(rc, 0);
}

}  // namespace
}  // namespace insd::nmea
