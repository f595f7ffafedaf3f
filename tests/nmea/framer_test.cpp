// LineFramer on its own: garbage, split reads, over-long lines, CR/LF variants.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "insd/nmea/line_framer.hpp"

namespace insd::nmea {
namespace {

std::vector<std::string> frame(LineFramer& f, std::string_view bytes) {
  std::vector<std::string> out;
  f.push(bytes, [&](std::string_view line) { out.emplace_back(line); });
  return out;
}

constexpr std::string_view kGga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";

TEST(LineFramer, SkipsAndCountsGarbageBeforeAndBetweenSentences) {
  LineFramer f;
  const auto lines = frame(f, std::string("\xff\x00noise", 7) + std::string(kGga) + "\r\nmore junk\r\n" +
                                  std::string(kGga) + "\r\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], kGga);
  EXPECT_EQ(f.counters().garbage_runs, 2u);
  EXPECT_EQ(f.counters().garbage_bytes, 7u + 9u);
}

TEST(LineFramer, ReassemblesSentencesSplitAcrossReadsAtEveryByte) {
  const std::string stream = std::string(kGga) + "\r\n" + std::string(kGga) + "\n";
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    LineFramer f;
    auto a = frame(f, std::string_view(stream).substr(0, cut));
    auto b = frame(f, std::string_view(stream).substr(cut));
    a.insert(a.end(), b.begin(), b.end());
    ASSERT_EQ(a.size(), 2u) << "cut at " << cut;
    EXPECT_EQ(a[0], kGga);
    EXPECT_EQ(a[1], kGga);
  }
}

TEST(LineFramer, AcceptsEveryLineEndingVariant) {
  LineFramer f;
  const auto lines = frame(f, "$A,1\r$A,2\n$A,3\r\n$A,4\n\r$A,5\r\n\r\n$A,6\n");
  ASSERT_EQ(lines.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(lines[i], "$A," + std::to_string(i + 1));
  EXPECT_EQ(f.counters().malformed(), 0u);
}

TEST(LineFramer, DropsAndCountsOverLongLinesWithoutOverrun) {
  LineFramer f(20);
  const std::string twenty = "$GPTXT,0123456789ABC";  // exactly 20 characters
  ASSERT_EQ(twenty.size(), 20u);
  const auto lines = frame(f, twenty + "\r\n" + twenty + "X\r\n" + std::string(5000, 'y') + "\r\n$" +
                                  std::string(500, 'z') + "\n" + twenty + "\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], twenty);
  EXPECT_EQ(lines[1], twenty);
  EXPECT_EQ(f.counters().too_long, 2u);
}

TEST(LineFramer, DefaultLimitKeepsLongStandardSentencesAndDropsProprietaryDumps) {
  LineFramer f;
  EXPECT_EQ(f.max_len(), 120u);
  // NMEA 4.10 GSV with four satellites and a signal id (over 82 characters with CR LF).
  const std::string gsv = "$GLGSV,3,1,11,65,12,345,23.5,66,45,123,34.2,67,78,234,41.0,68,23,012,28.7,1*7E";
  const std::string chn(190, 'C');
  const auto lines = frame(f, gsv + "\r\n$PMTKCHN," + chn + "\r\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], gsv);
  EXPECT_EQ(f.counters().too_long, 1u);
}

TEST(LineFramer, ResynchronisesOnDollarWhenALineEndWasLost) {
  LineFramer f;
  const auto lines = frame(f, "$GPGGA,1234$GPRMC,5678\r\n!AIVDM,1\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "$GPRMC,5678");
  EXPECT_EQ(lines[1], "!AIVDM,1");
  EXPECT_EQ(f.counters().interrupted, 1u);
}

TEST(LineFramer, DropsALineWithANonPrintableByte) {
  LineFramer f;
  const auto lines = frame(f, std::string("$GPVTG,,,,\xff,,,,,N*30\r\n") + "$GPVTG,,,,,,,,,N*30\r\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "$GPVTG,,,,,,,,,N*30");
  EXPECT_EQ(f.counters().bad_bytes, 1u);
}

TEST(LineFramer, StampsEachLineWithTheArrivalOfItsFirstByte) {
  LineFramer f;
  std::vector<std::int64_t> stamps;
  auto on = [&](std::string_view, std::int64_t t) { stamps.push_back(t); };
  f.push("$GPGGA,1", 100, on);
  f.push("23\r\n$GPRMC", 200, on);
  f.push(",1\r\n", 300, on);
  ASSERT_EQ(stamps.size(), 2u);
  EXPECT_EQ(stamps[0], 100);
  EXPECT_EQ(stamps[1], 200);
}

TEST(LineFramer, ResetForgetsAPartialLine) {
  LineFramer f;
  std::vector<std::string> lines;
  f.push("$GPGGA,partial", [&](std::string_view l) { lines.emplace_back(l); });
  f.reset();
  f.push("rest\r\n$A,1\r\n", [&](std::string_view l) { lines.emplace_back(l); });
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "$A,1");
}

}  // namespace
}  // namespace insd::nmea
