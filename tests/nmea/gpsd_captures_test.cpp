// Real receiver captures from gpsd's regression suite, decoded by insd and compared with gpsd's
// own decoding (.chk: each sentence followed by the JSON gpsd reported after it).
//
// gpsd reports after every sentence; insd reports once per epoch. Each insd fix is compared with
// the last TPV gpsd emitted within the same epoch (the sentences from the epoch's first one up to
// the one that closed it). gpsd also emits provisional TPVs without a time mid-cycle, with
// heuristics of its own (e.g. a GGA of quality 0 reported as a 2D fix): for those only the
// position is compared, and only when insd has one. Dates before 2019-04-07 in .chk are shifted
// by 1024 weeks (gpsd's rollover handling at the time of capture), so only the time of day is
// compared for them.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "insd/nmea/fix_assembler.hpp"
#include "test_data.hpp"

namespace insd::nmea {
namespace {

std::optional<double> json_number(const std::string& j, const std::string& key) {
  const auto p = j.find("\"" + key + "\":");
  if (p == std::string::npos) return std::nullopt;
  return std::stod(j.substr(p + key.size() + 3));
}
std::optional<std::string> json_string(const std::string& j, const std::string& key) {
  const auto p = j.find("\"" + key + "\":\"");
  if (p == std::string::npos) return std::nullopt;
  const auto start = p + key.size() + 4;
  return j.substr(start, j.find('"', start) - start);
}

struct Record {
  std::string sentence;
  std::optional<std::string> tpv;  // the last TPV gpsd printed after this sentence
};

std::vector<Record> load_chk(const std::string& path) {
  std::vector<Record> out;
  for (const std::string& line : testing::read_lines(path)) {
    if (line.empty()) continue;
    if (line[0] == '{') {
      if (line.find("\"class\":\"TPV\"") != std::string::npos && !out.empty()) out.back().tpv = line;
    } else if (line[0] != '#') {
      out.push_back({line, std::nullopt});
    }
  }
  return out;
}

struct CaptureResult {
  int fixes = 0;
  int compared_with_time = 0;
  int compared_position = 0;
  int compared_no_fix = 0;
};

constexpr std::int64_t kLineSpacingNs = 1'000'000;  // 1 ms per line: never an epoch timeout

void compare(const GnssFix& f, const std::string& tpv, CaptureResult& r) {
  const int mode = static_cast<int>(*json_number(tpv, "mode"));
  const auto time = json_string(tpv, "time");
  if (mode == 1) {
    EXPECT_EQ(f.fix_type, FixType::kNone) << tpv;
    ++r.compared_no_fix;
    return;
  }
  if (time) {
    EXPECT_EQ(static_cast<int>(f.fix_type), mode) << tpv;
    // Time of day always; the whole date when gpsd's is not shifted by its rollover handling.
    int y = 0, mo = 0, d = 0, h = 0, mi = 0;
    double s = 0;
    ASSERT_EQ(std::sscanf(time->c_str(), "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &s), 6);
    const std::int64_t tod_ns = (h * 3600LL + mi * 60LL) * kNsPerSecond + std::llround(s * 1e9);
    EXPECT_EQ(f.utc_ns % kNsPerDay, tod_ns) << tpv;
    if (*time >= std::string("2019-04-07")) {
      EXPECT_TRUE(f.flags & kGnssHasUtcDate);
      EXPECT_EQ(f.utc_ns / kNsPerDay, days_from_civil(y, mo, d)) << tpv;
    }
    ++r.compared_with_time;
  } else if (f.fix_type == FixType::kNone) {
    // gpsd's provisional position from a sentence its receiver flags invalid; insd drops it.
    EXPECT_EQ(f.gga_quality, 0) << tpv;
    return;
  }
  ASSERT_NE(f.fix_type, FixType::kNone) << tpv;
  EXPECT_NEAR(f.lat_deg, *json_number(tpv, "lat"), 1e-7) << tpv;
  EXPECT_NEAR(f.lon_deg, *json_number(tpv, "lon"), 1e-7) << tpv;
  if (auto v = json_number(tpv, "altHAE")) {
    EXPECT_NEAR(f.alt_hae_m, *v, 1e-3) << tpv;
  }
  if (auto v = json_number(tpv, "altMSL")) {
    EXPECT_NEAR(f.alt_msl_m, *v, 1e-3) << tpv;
  }
  // gpsd derives a speed from successive positions when a cycle has no RMC/VTG yet; insd only
  // reports what the receiver measured, so speed and track are compared when the TPV has a track
  // (i.e. came from RMC/VTG).
  if (auto v = json_number(tpv, "track")) {
    EXPECT_NEAR(f.course_deg, *v, 1e-4) << tpv;
    EXPECT_NEAR(f.speed_m_s, *json_number(tpv, "speed"), 1e-3) << tpv;
  }
  ++r.compared_position;
}

CaptureResult run_capture(const std::string& name) {
  const std::string base = testing::data_dir() + "/nmea/gpsd/" + name;
  const auto records = load_chk(base + ".chk");
  // The .log and the .chk list the same sentences in the same order.
  std::vector<std::string> log;
  for (const auto& l : testing::read_lines(base)) {
    if (!l.empty() && l[0] != '#') log.push_back(l);
  }
  EXPECT_EQ(log.size(), records.size());

  FixAssembler::Options o;
  o.max_len = 0;  // compare every sentence gpsd saw
  FixAssembler a(o);
  CaptureResult r;
  // A fix is stamped with its first sentence's time, i.e. that sentence's index here; it covers the
  // sentences up to the one that closed it.
  auto check = [&](const GnssFix& f, std::size_t end) {
    ++r.fixes;
    std::optional<std::string> tpv;
    for (std::size_t i = static_cast<std::size_t>(f.t_ns / kLineSpacingNs); i < end; ++i) {
      if (records[i].tpv) tpv = records[i].tpv;
    }
    if (tpv) compare(f, *tpv, r);
  };
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto t = static_cast<std::int64_t>(i) * kLineSpacingNs;
    if (auto f = a.feed(records[i].sentence, t)) {
      check(*f, i);
    }
  }
  if (auto f = a.poll(0, true)) check(*f, records.size());
  // Nothing real is malformed; the only rejections are sentences sent without a checksum
  // (MediaTek's $POLYN start-up notes), which strict mode refuses.
  std::uint64_t no_checksum = 0;
  for (const auto& rec : records) no_checksum += rec.sentence.find('*') == std::string::npos;
  EXPECT_EQ(a.counters()[Reject::kChecksumMissing], no_checksum) << name;
  EXPECT_EQ(a.counters().malformed(), no_checksum) << name;
  return r;
}

TEST(GpsdCaptures, Mtk3301MatchesGpsdFixByFix) {
  const auto r = run_capture("mtk-3301.log");
  EXPECT_EQ(r.compared_with_time, 3);
  EXPECT_GE(r.compared_no_fix, 6);
}

TEST(GpsdCaptures, Mtk3329MatchesGpsdFixByFix) {
  const auto r = run_capture("mtk-3329.log");
  EXPECT_EQ(r.compared_with_time, 5);
}

TEST(GpsdCaptures, UbloxWithoutFixReportsNoFixEveryEpoch) {
  const auto r = run_capture("ublox-lea-5q.log");
  EXPECT_EQ(r.compared_with_time, 0);
  EXPECT_GE(r.compared_no_fix, 9);
}

TEST(GpsdCaptures, WeekRolloverDateOf2019IsCorrected) {
  const auto r = run_capture("april6_2019.log");
  EXPECT_EQ(r.compared_with_time, 1);
  EXPECT_EQ(r.compared_position, 2);  // including the RMC whose date field is "2208-1"
}

}  // namespace
}  // namespace insd::nmea
