// insd-eval's UAV figures on small hand-made data sets (CSV and nmea.log files written here, read
// by the same readers insd-eval uses): height above take-off, the raw GPS's own error, and the
// horizontal error at the end of each gap in the fixes. Every expected number is worked out in
// the comment beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "../../tools/insd-eval/report.hpp"
#include "insd/asl/asl_streams.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/asl/gnss_fixes.hpp"
#include "insd/eval/evaluate.hpp"
#include "insd/eval/gnss_scores.hpp"
#include "insd/eval/recording.hpp"
#include "temp_dir.hpp"

namespace insd::eval {
namespace {

using test::TempDir;

constexpr const char* kTruthHeader =
    "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n";

// The origin at (0 deg, 0 deg, 100 m), t = 0 at 12:00:00 UTC on 2024-03-01 (or as given).
void write_dataset_toml(const TempDir& d, const std::string& folder,
                        const std::string& utc_start = "2024-03-01T12:00:00Z") {
  d.write(folder + "/dataset.toml",
          "name = \"hand-made\"\ntruth = \"navigation\"\nworld_frame = \"NED\"\ngnss_time_utc_start = \"" + utc_start +
              "\"\n[origin]\nlat_deg = 0.0\nlon_deg = 0.0\nalt_m = 100.0\n");
}

std::string row(std::int64_t t_ns, double n, double e, double d) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%lld,%.9g,%.9g,%.9g,1,0,0,0\n", static_cast<long long>(t_ns), n, e, d);
  return buf;
}

std::string with_checksum(const std::string& body) {
  unsigned char x = 0;
  for (const char c : body) x = static_cast<unsigned char>(x ^ static_cast<unsigned char>(c));
  char cs[4];
  std::snprintf(cs, sizeof cs, "%02X", x);
  return "$" + body + "*" + cs;
}

// A GGA + RMC epoch at the origin's latitude and longitude, received 50 ms after its UTC second.
std::string epoch_at_origin(int second, double alt_m) {
  const std::int64_t received_ns = std::int64_t{second} * 1'000'000'000 + 50'000'000;
  char hms[16], alt[16];
  std::snprintf(hms, sizeof hms, "1200%02d.000", second);
  std::snprintf(alt, sizeof alt, "%.2f", alt_m);
  const std::string t = std::to_string(received_ns) + ",";
  return t + with_checksum(std::string("GPGGA,") + hms + ",0000.00000,N,00000.00000,E,1,09,0.9," + alt + ",M,0.0,M,,") +
         "\n" + t + with_checksum(std::string("GPRMC,") + hms + ",A,0000.00000,N,00000.00000,E,0.0,0.0,010324,,,A") + "\n";
}

struct Loaded {
  asl::DatasetInfo info;
  std::vector<TruthSample> truth;
  Recording rec;
};

Loaded load(const TempDir& d) {
  Loaded l;
  l.info = asl::read_dataset_info(d.path() / "data");
  l.truth = truth_in_ned(asl::read_truth(d.path() / "data"), l.info);
  l.rec = read_recording(d.path() / "rec");
  return l;
}

// A data set (data/) whose truth climbs straight up: down = first_down_m - climb_m * i at i s.
void write_climb(const TempDir& d, int samples, double first_down_m, double climb_m) {
  write_dataset_toml(d, "data");
  std::string truth = kTruthHeader;
  for (int i = 0; i < samples; ++i) truth += row(std::int64_t{i} * 1'000'000'000, 0.0, 0.0, first_down_m - climb_m * i);
  d.write("data/state_groundtruth_estimate0/data.csv", truth);
}

// The data set's truth (data/) with the nav0 rows given (rec/), scored as insd-eval does.
Evaluation evaluate_height(const TempDir& d, const std::string& nav_csv, Loaded& l) {
  d.write("rec/nav0/data.csv", nav_csv);
  l = load(d);
  Evaluation ev = evaluate(l.truth, l.info, l.rec.track);
  EXPECT_TRUE(ev.ok) << ev.problem;
  return ev;
}

TEST(HeightAboveTakeoff, RmseAgainstTheTruthsHeightAboveItsFirstSample) {
  TempDir d;
  // Truth down 2, -8, -18, -28, -38 m at 0..4 s: 0, 10, 20, 30, 40 m above the first sample.
  write_climb(d, 5, 2.0, 10.0);
  // Estimated 0, 11, 20, 27 m: errors 0, +1, 0, -3, so RMSE sqrt(10 / 4) = 1.5811 m, max 3 m. The
  // last row has no height (empty): not scored, not a zero.
  Loaded l;
  const Evaluation ev = evaluate_height(
      d,
      "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],height_above_takeoff [m]\n"
      "0,1,0,0,0,0\n1000000000,1,0,0,0,11\n2000000000,1,0,0,0,20\n3000000000,1,0,0,0,27\n4000000000,1,0,0,0,\n",
      l);
  EXPECT_EQ(ev.scores.height_scored, 4u);
  EXPECT_NEAR(ev.scores.height_above_takeoff_rmse_m, std::sqrt(2.5), 1e-9);
  EXPECT_NEAR(ev.scores.height_above_takeoff_max_m, 3.0, 1e-9);
}

TEST(HeightAboveTakeoff, ARecordingWithoutTheColumnSaysNotAvailableNeverZero) {
  TempDir d;
  write_climb(d, 3, 0.0, 1.0);
  // A nav0 written before the column existed.
  Loaded l;
  const Evaluation ev = evaluate_height(
      d, "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n0,1,0,0,0\n1000000000,1,0,0,0\n2000000000,1,0,0,0\n", l);
  EXPECT_EQ(ev.scores.height_scored, 0u);
  EXPECT_TRUE(std::isnan(ev.scores.height_above_takeoff_rmse_m));
  std::ostringstream text, json;
  eval_tool::print_text(text, l.info, ev, {}, 0);
  eval_tool::print_json(json, l.info, ev, {}, 0);
  EXPECT_NE(text.str().find("height     above take-off RMSE n/a m (max n/a), 0 samples"), std::string::npos)
      << text.str();
  EXPECT_NE(json.str().find("\"height_above_takeoff_rmse_m\": null"), std::string::npos) << json.str();
}

TEST(StaticDataSet, ItsJsonKeepsTheLocalPositionsDriftThoughNoAttitudeIsScored) {
  TempDir d;
  // Truth at rest for 4 s, every sample flagged not moving: one rest, no moving sample, so
  // nothing is scored; the local position creeps 0, 0.01, 0.03, 0.03, 0.02 m north: it moved
  // 0.03 m at most.
  write_dataset_toml(d, "data");
  std::string truth =
      "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],moving []\n";
  for (int i = 0; i < 5; ++i) truth += std::to_string(std::int64_t{i} * 1'000'000'000) + ",0,0,0,1,0,0,0,0\n";
  d.write("data/state_groundtruth_estimate0/data.csv", truth);
  std::string nav = "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],odom_x [m],odom_y [m],odom_z [m]\n";
  const double creep[] = {0.0, 0.01, 0.03, 0.03, 0.02};
  for (int i = 0; i < 5; ++i) nav += std::to_string(std::int64_t{i} * 1'000'000'000) + ",1,0,0,0," +
                                     std::to_string(creep[i]) + ",0,0\n";
  d.write("rec/nav0/data.csv", nav);
  const Loaded l = load(d);
  const Evaluation ev = evaluate(l.truth, l.info, l.rec.track);
  EXPECT_FALSE(ev.ok);
  std::ostringstream json;
  eval_tool::print_json(json, l.info, ev, {}, 0);
  EXPECT_NE(json.str().find("\"error\": "), std::string::npos) << json.str();
  EXPECT_NE(json.str().find("\"rests\": 1"), std::string::npos) << json.str();
  EXPECT_NE(json.str().find("\"rest_drift_max_m\": 0.03"), std::string::npos) << json.str();
}

// Truth flies north at 1 m/s from the origin, 2 m up (down -2), sampled every 0.5 s for 15 s.
// The estimate stays at the origin's latitude and longitude at 10 Hz until 12 s, so its
// horizontal error at time t is t metres.
void write_flight(const TempDir& d) {
  write_dataset_toml(d, "data");
  std::string truth = kTruthHeader;
  for (int i = 0; i <= 30; ++i) truth += row(std::int64_t{i} * 500'000'000, 0.5 * i, 0.0, -2.0);
  d.write("data/state_groundtruth_estimate0/data.csv", truth);
  std::string nav = "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],lat [deg],lon [deg],alt [m]\n";
  for (int i = 0; i <= 120; ++i) nav += std::to_string(std::int64_t{i} * 100'000'000) + ",1,0,0,0,0,0,102\n";
  d.write("rec/nav0/data.csv", nav);
}

TEST(RawGps, RmseOfItsFixesAgainstTheTruthAtTheFixesUtc) {
  TempDir d;
  write_flight(d);
  // Fixes at the origin at UTC 1, 2, 3 s (received 50 ms later): horizontal errors 1, 2, 3 m
  // against the truth at the UTC time (not 1.05, 2.05, 3.05), RMSE sqrt(14 / 3) = 2.1602 m.
  // Heights 100 and 104 m against the truth's 102 m: vertical errors +2, -2, +2, RMSE 2 m.
  d.write("data/gnss0/nmea.log", epoch_at_origin(1, 100.0) + epoch_at_origin(2, 104.0) + epoch_at_origin(3, 100.0));
  const Loaded l = load(d);
  const GnssScores g = score_gnss(l.truth, l.info, asl::read_gnss_fixes(d.path() / "data"), l.rec.track);
  EXPECT_EQ(g.fixes, 3u);
  EXPECT_EQ(g.scored, 3u);
  EXPECT_NEAR(g.horizontal_rmse_m, std::sqrt(14.0 / 3.0), 1e-6);
  EXPECT_NEAR(g.vertical_rmse_m, 2.0, 1e-6);
  EXPECT_TRUE(g.fix_time_from_utc);
  EXPECT_TRUE(g.gaps.empty());
  EXPECT_TRUE(std::isnan(g.gap_end_max_m));
}

TEST(RawGps, ADeclaredUtcStartThatIsNotTheDataClockFallsBackToReceptionTimes) {
  TempDir d;
  write_flight(d);
  // The data set says t = 0 was 11:59:59, so the fixes' UTC would put them 0.95 s after they were
  // received: no receiver's latency. They are placed at 1.05, 2.05, 3.05 s instead: horizontal
  // errors 1.05, 2.05, 3.05 m, RMSE sqrt((1.05^2 + 2.05^2 + 3.05^2) / 3) = 2.2030 m.
  write_dataset_toml(d, "data", "2024-03-01T11:59:59Z");
  d.write("data/gnss0/nmea.log", epoch_at_origin(1, 102.0) + epoch_at_origin(2, 102.0) + epoch_at_origin(3, 102.0));
  const Loaded l = load(d);
  const GnssScores g = score_gnss(l.truth, l.info, asl::read_gnss_fixes(d.path() / "data"), l.rec.track);
  EXPECT_FALSE(g.fix_time_from_utc);
  EXPECT_NEAR(g.horizontal_rmse_m, std::sqrt((1.05 * 1.05 + 2.05 * 2.05 + 3.05 * 3.05) / 3.0), 1e-6);
}

TEST(GnssGaps, EachGapLongerThanTheThresholdWithTheErrorAtItsEnd) {
  TempDir d;
  write_flight(d);
  // Fixes received at 1.05, 2.05, 3.05 | a 5 s gap | 8.05, 9.05, 10.05 (1 s apart: no gap) | a
  // 4 s gap | 14.05.
  std::string log;
  for (const int s : {1, 2, 3, 8, 9, 10, 14}) log += epoch_at_origin(s, 102.0);
  d.write("data/gnss0/nmea.log", log);
  const Loaded l = load(d);
  const GnssScores g = score_gnss(l.truth, l.info, asl::read_gnss_fixes(d.path() / "data"), l.rec.track);
  ASSERT_EQ(g.gaps.size(), 2u);
  // Gap 1: from the fix at 3.05 s, 5 s long; the estimate's last output more than 20 ms before
  // the fix at 8.05 s is the one at 8.0 s, where the truth is 8 m north of it.
  EXPECT_NEAR(g.gaps[0].start_s, 3.05, 1e-9);
  EXPECT_NEAR(g.gaps[0].length_s, 5.0, 1e-9);
  EXPECT_NEAR(g.gaps[0].end_horizontal_error_m, 8.0, 1e-6);
  // Gap 2: from 10.05 s, 4 s long; the estimate stopped at 12 s, so nothing in the last second
  // before 14.05 s: not available (NaN), and not part of the max.
  EXPECT_NEAR(g.gaps[1].start_s, 10.05, 1e-9);
  EXPECT_NEAR(g.gaps[1].length_s, 4.0, 1e-9);
  EXPECT_TRUE(std::isnan(g.gaps[1].end_horizontal_error_m));
  EXPECT_NEAR(g.gap_end_max_m, 8.0, 1e-6);
  // Inside the gaps the error is worst where the estimate is furthest behind: at 8.0 s in the
  // first (its end), at 12.0 s in the second (its last output), so 12 m overall.
  EXPECT_NEAR(g.gaps[0].max_horizontal_error_m, 8.0, 1e-6);
  EXPECT_NEAR(g.gaps[1].max_horizontal_error_m, 12.0, 1e-6);
  EXPECT_NEAR(g.gap_max_m, 12.0, 1e-6);

  // A longer threshold leaves only the 5 s gap.
  GnssScoreOptions five;
  five.min_gap_s = 4.5;
  EXPECT_EQ(score_gnss(l.truth, l.info, asl::read_gnss_fixes(d.path() / "data"), l.rec.track, five).gaps.size(), 1u);

  // The text report lists each gap and the max.
  std::ostringstream text;
  eval_tool::print_text(text, l.info, evaluate(l.truth, l.info, l.rec.track), {"data set", g}, 0);
  EXPECT_NE(text.str().find("GNSS gaps  2, end-of-gap horizontal error max 8.000 m"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("gap at 3.05 s, 5.00 s long: horizontal error 8.000 m at its end"), std::string::npos);
  EXPECT_NE(text.str().find("gap at 10.05 s, 4.00 s long: horizontal error n/a m at its end, 12.000 m at most"),
            std::string::npos);
  EXPECT_NE(text.str().find("inside a gap max 12.000 m"), std::string::npos) << text.str();
}

TEST(TimeToPosition, FromTheFirstFixToTheEstimatesFirstPosition) {
  TempDir d;
  write_flight(d);
  // The estimate publishes no position (empty latitude and longitude) before 4.0 s, as an INS
  // before its alignment; the first fix arrives at 1.05 s: 2.95 s to a position.
  std::string nav = "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],lat [deg],lon [deg],alt [m]\n";
  for (int i = 0; i <= 120; ++i) {
    nav += std::to_string(std::int64_t{i} * 100'000'000) + (i < 40 ? ",1,0,0,0,,,\n" : ",1,0,0,0,0,0,102\n");
  }
  d.write("rec/nav0/data.csv", nav);
  d.write("data/gnss0/nmea.log", epoch_at_origin(1, 102.0) + epoch_at_origin(2, 102.0));
  const Loaded l = load(d);
  const GnssScores g = score_gnss(l.truth, l.info, asl::read_gnss_fixes(d.path() / "data"), l.rec.track);
  EXPECT_NEAR(g.time_to_position_s, 2.95, 1e-9);
  std::ostringstream json;
  eval_tool::print_json(json, l.info, evaluate(l.truth, l.info, l.rec.track), {"data set", g}, 0);
  EXPECT_NE(json.str().find("\"time_to_position_s\": 2.95"), std::string::npos) << json.str();
  // Without a position after the first fix: not available, never 0.
  std::vector<EstimateSample> none = l.rec.track.samples();
  for (EstimateSample& s : none) s.lla = kNaN3;
  EXPECT_TRUE(std::isnan(
      score_gnss(l.truth, l.info, asl::read_gnss_fixes(d.path() / "data"), EstimateTrack(none)).time_to_position_s));
}

TEST(GnssGaps, TheRecordingsFixesOnItsOwnClockAreUsedWithTheTimeOffset) {
  TempDir d;
  write_flight(d);
  // The same 5 s gap as seen in a real-time recording stamped 1000 s later: both the fixes and
  // the estimate are shifted back by the offset, so the end error is still 8 m at 8.0 s.
  std::string log;
  for (const int s : {1, 2, 3, 8}) log += epoch_at_origin(s, 102.0);
  d.write("data/gnss0/nmea.log", log);
  const Loaded l = load(d);
  std::vector<GnssFix> fixes = asl::read_gnss_fixes(d.path() / "data");
  std::vector<EstimateSample> shifted = l.rec.track.samples();
  constexpr std::int64_t kOffset = 1'000'000'000'000;
  for (GnssFix& f : fixes) f.t_ns += kOffset;
  for (EstimateSample& s : shifted) s.t_ns += kOffset;
  GnssScoreOptions o;
  o.fix_time_offset_ns = kOffset;
  o.estimate_time_offset_ns = kOffset;
  const GnssScores g = score_gnss(l.truth, l.info, fixes, EstimateTrack(shifted), o);
  ASSERT_EQ(g.gaps.size(), 1u);
  EXPECT_NEAR(g.gaps[0].start_s, 3.05, 1e-9);
  EXPECT_NEAR(g.gaps[0].end_horizontal_error_m, 8.0, 1e-6);
  EXPECT_NEAR(g.horizontal_rmse_m, std::sqrt((1.0 + 4.0 + 9.0 + 64.0) / 4.0), 1e-6);
}

}  // namespace
}  // namespace insd::eval
