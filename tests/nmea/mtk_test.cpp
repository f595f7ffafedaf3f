// MediaTek set-up: the commands insd sends are byte for byte those of the LS20031 notes, and the
// acknowledgements are read and matched to them.
#include <gtest/gtest.h>

#include "insd/nmea/mtk.hpp"
#include "test_data.hpp"

namespace insd::nmea {
namespace {

// The notes' "$PMTK...*hh<TAB>comment" line that starts with `prefix`.
std::string from_notes(const std::string& prefix) {
  for (const auto& l : testing::read_lines(testing::data_dir() + "/nmea/mtk_ls20031_notes.txt")) {
    if (l.rfind(prefix, 0) == 0) return l.substr(0, l.find('\t')) + "\r\n";
  }
  throw std::runtime_error("not in the notes: " + prefix);
}

TEST(MtkCommands, RateCommandsMatchTheLs20031Notes) {
  EXPECT_EQ(mtk_set_rate(1), from_notes("$PMTK220,1000*"));
  EXPECT_EQ(mtk_set_rate(5), from_notes("$PMTK220,200*"));
  EXPECT_EQ(mtk_set_rate(10), from_notes("$PMTK220,100*"));
  EXPECT_FALSE(mtk_set_rate(2));
}

TEST(MtkCommands, BaudCommandsMatchTheLs20031Notes) {
  for (int baud : {9600, 38400, 57600, 115200}) {
    EXPECT_EQ(mtk_set_baud(baud), from_notes("$PMTK251," + std::to_string(baud) + "*"));
  }
  EXPECT_FALSE(mtk_set_baud(12345));
}

TEST(MtkCommands, SentenceSelectionMatchesTheLs20031Notes) {
  EXPECT_EQ(mtk_set_output({"RMC", "GGA"}), from_notes("$PMTK314,0,1,0,1,0,0,"));
  EXPECT_EQ(mtk_set_output({"GGA", "GSA", "RMC"}), from_notes("$PMTK314,0,1,0,1,1,0,"));
  EXPECT_FALSE(mtk_set_output({"RMC", "ZDA"}));
}

TEST(MtkAck, ParsesAcknowledgementsAndIgnoresEverythingElse) {
  const auto ok = parse_mtk_ack("$PMTK001,220,3*30");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->command, 220);
  EXPECT_TRUE(ok->success());
  const auto failed = parse_mtk_ack("$PMTK001,604,1*30");  // from gpsd's mtk-3329 capture
  ASSERT_TRUE(failed);
  EXPECT_EQ(failed->command, 604);
  EXPECT_EQ(failed->flag, 1);
  EXPECT_FALSE(parse_mtk_ack("$PMTK001,220,3*31"));  // bad checksum
  EXPECT_FALSE(parse_mtk_ack("$PMTK705,AXN_1.30,0145,Fastrax IT500,*67"));
  EXPECT_FALSE(parse_mtk_ack("$PMTK001,220,7*34"));
}

TEST(MtkSetup, MatchesAcknowledgementsToCommandsAndExpiresTheRest) {
  std::string error;
  MtkSetup s = MtkSetup::plan(5, 115200, {"RMC", "GGA"}, error);
  ASSERT_TRUE(error.empty());
  ASSERT_EQ(s.steps().size(), 3u);
  EXPECT_EQ(s.steps()[0].command, 251);  // baud first: the rest is sent at the new rate
  EXPECT_EQ(s.steps()[1].command, 220);
  EXPECT_EQ(s.steps()[2].command, 314);
  for (auto& step : s.steps()) step.sent_ns = 1000;
  ASSERT_NE(s.on_ack(MtkAck{220, 3}), nullptr);
  ASSERT_NE(s.on_ack(MtkAck{314, 2}), nullptr);
  EXPECT_EQ(s.on_ack(MtkAck{999, 3}), nullptr);
  EXPECT_FALSE(s.settled());
  const auto expired = s.expire(1000 + 2'000'000'000, 1'000'000'000);
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0]->command, 251);
  EXPECT_TRUE(s.settled());
  EXPECT_EQ(s.steps()[1].state, MtkSetup::State::kAcknowledged);
  EXPECT_EQ(s.steps()[2].state, MtkSetup::State::kRefused);
}

TEST(MtkSetup, RefusesSettingsTheReceiverCannotTake) {
  std::string error;
  MtkSetup::plan(7, 0, {}, error);
  EXPECT_NE(error.find("1, 5 or 10"), std::string::npos);
  MtkSetup::plan(0, 0, {"XYZ"}, error);
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace insd::nmea
