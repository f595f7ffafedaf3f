// A replayed gnss0/nmea.log is framed by the serial port's rule (nmea::LineFramer): a sentence
// with bytes before its '$' is decoded, as gpsd decodes it, and the skipped bytes are counted in
// the source's statistics line instead of the epoch losing its RMC (speed and course).
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "../eval/temp_dir.hpp"
#include "../nmea/test_data.hpp"
#include "fake_source_context.hpp"
#include "insd/replay/replay_source.hpp"

namespace insd::replay {
namespace {

using test::FakeSourceContext;
using test::TempDir;

constexpr std::int64_t kLineSpacingNs = 1'000'000;  // 1 ms a line: epochs close on a new time only

// A data set whose GNSS is the capture's sentences, one a line, 1 ms apart, and two IMU samples
// spanning them (the replay crops every stream to the IMU's start).
void write_dataset(const TempDir& dir, const std::vector<std::string>& sentences) {
  dir.write("dataset.toml", "name = \"nmea framing\"\n");
  dir.write("imu0/data.csv",
            "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
            "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n0,0,0,0,0,0,-9.81\n1000000000,0,0,0,0,0,-9.81\n");
  std::string log;
  for (std::size_t i = 0; i < sentences.size(); ++i) {
    log += std::to_string(static_cast<std::int64_t>(i + 1) * kLineSpacingNs) + "," + sentences[i] + "\n";
  }
  dir.write("gnss0/nmea.log", log);
}

struct Replayed {
  std::vector<GnssFix> fixes;
  std::uint64_t malformed = 0;
  std::string statistics;  // the source's log line about gnss0/nmea.log
};

Replayed replay(const TempDir& dir) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink));
  ReplaySource src;
  const Status c = src.configure(PluginConfig{toml::table{{"path", dir.path().string()}}, "source[0] replay", "", {}});
  FakeSourceContext ctx;
  const Status r = c ? src.run(ctx) : c;
  const auto logged = sink->last_formatted();
  spdlog::set_default_logger(previous);
  EXPECT_TRUE(r.is_ok()) << r.message();
  Replayed out;
  for (const SensorRecord& rec : ctx.records) {
    if (rec.kind == RecordKind::kGnss) out.fixes.push_back(rec.gnss);
  }
  out.malformed = ctx.malformed;
  for (const auto& l : logged) {
    if (l.find("gnss0/nmea.log") != std::string::npos) out.statistics = l;
  }
  return out;
}

double number(const std::string& tpv, const char* key) { return std::stod(nmea::testing::json_member(tpv, key)); }

TEST(ReplayNmeaFraming, ASpaceBeforeAnRmcsDollarIsSkippedCountedAndTheEpochKeepsSpeedAndCourse) {
  const std::string capture = test::data_dir().string() + "/nmea/gpsd/mtk-3329.log";
  const std::vector<std::string> gpsd = nmea::testing::gpsd_rmc_tpvs(capture);
  ASSERT_EQ(gpsd.size(), 5u);
  TempDir clean, spaced;
  write_dataset(clean, nmea::testing::with_space_before_rmc(capture, -1));
  write_dataset(spaced, nmea::testing::with_space_before_rmc(capture, 1));

  const Replayed a = replay(clean);
  const Replayed b = replay(spaced);
  ASSERT_EQ(b.fixes.size(), gpsd.size());
  ASSERT_EQ(a.fixes.size(), b.fixes.size());
  for (std::size_t i = 0; i < gpsd.size(); ++i) {
    // Every epoch, the spaced one included, has gpsd's speed and course, the same as without it.
    EXPECT_TRUE(b.fixes[i].flags & kGnssHasVelocity) << "fix " << i;
    EXPECT_NEAR(b.fixes[i].speed_m_s, number(gpsd[i], "speed"), 1e-3) << "fix " << i;
    EXPECT_NEAR(b.fixes[i].course_deg, number(gpsd[i], "track"), 1e-4) << "fix " << i;
    EXPECT_EQ(b.fixes[i].speed_m_s, a.fixes[i].speed_m_s);
    EXPECT_EQ(b.fixes[i].t_ns, a.fixes[i].t_ns);
  }
  EXPECT_NEAR(b.fixes[1].speed_m_s, 0.23 * 1852.0 / 3600.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.fixes[1].course_deg, 30.68);
  // The skipped byte is one run of junk: counted as malformed input, like the serial port's.
  EXPECT_EQ(b.malformed, a.malformed + 1);
  EXPECT_NE(a.statistics.find("0 byte(s) skipped before a start character (0 run(s))"), std::string::npos)
      << a.statistics;
  EXPECT_NE(b.statistics.find("1 byte(s) skipped before a start character (1 run(s))"), std::string::npos)
      << b.statistics;
}

}  // namespace
}  // namespace insd::replay
