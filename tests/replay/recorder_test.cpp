#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "../eval/temp_dir.hpp"
#include "../support/output_record.hpp"
#include "fake_source_context.hpp"
#include "run_replay.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/eval/recording.hpp"
#include "insd/recorder/recorder_sink.hpp"
#include "insd/replay/replay_source.hpp"
#include "record_bytes.hpp"

namespace insd::recorder {
namespace {

using test::FakeSourceContext;
using test::read_text;
using test::TempDir;

FakeSourceContext replay(const std::filesystem::path& path, double stop_s) {
  return test::run_replay(toml::table{{"path", path.string()}, {"stop_s", stop_s}});
}

OutputRecord as_output(const SensorRecord& s) {
  OutputRecord o;
  o.kind = s.kind;
  switch (s.kind) {
    case RecordKind::kImu: o.imu = s.imu; break;
    case RecordKind::kMag: o.mag = s.mag; break;
    case RecordKind::kGnss: o.gnss = s.gnss; break;
    case RecordKind::kBaro: o.baro = s.baro; break;
    default: o.truth = s.truth; break;
  }
  return o;
}

// A stand-in navigation output: a deterministic function of the IMU record.
NavState nav_from(const ImuSample& s) {
  NavState n;
  n.t_ns = s.t_ns;
  const double a = static_cast<double>(s.counter) * 1e-3;
  n.q_nb = {std::cos(a), 0.0, 0.0, std::sin(a)};
  n.euler_rad = {0.0, 0.0, 2.0 * a};
  n.lat_deg = -32.830774 + a * 1e-6;
  n.lon_deg = -68.792782;
  n.alt_m = 700.125;
  n.p_ned_m = {a, -a, 0.5};
  n.v_ned_m_s = {1.0 / 3.0, 0.0, 0.0};
  n.att_var_rad2 = {1e-6, 2e-6, 3e-6};
  std::strncpy(n.estimator, "ekf", sizeof n.estimator);
  n.health = kHealthAtRest;
  n.validity = kNavAttitudeValid | kNavVelocityValid | kNavPositionValid;  // all of it is scored
  return n;
}

struct RecordedRun {
  TempDir dir;
  std::vector<SensorRecord> input;
  std::vector<NavState> nav;
};

// Replays `data` for `stop_s` into a recorder (raw on) with a NavState after every IMU sample.
void record(const std::filesystem::path& data, double stop_s, RecordedRun& run, SiteInfo site = {}) {
  run.input = replay(data, stop_s).records;
  RecorderSink sink;
  const std::filesystem::path cfg = run.dir.write("run.toml", "[runtime]\nrate_hz = 100\n");
  const toml::table o{{"path", (run.dir.path() / "rec").string()}, {"raw", true}};
  ASSERT_TRUE(sink.configure(PluginConfig{o, "recorder", cfg.string(), site}).is_ok());
  ASSERT_TRUE(sink.start().is_ok());
  for (const SensorRecord& s : run.input) {
    sink.consume(as_output(s));
    if (s.kind == RecordKind::kImu) {
      OutputRecord nav;
      nav.kind = RecordKind::kNav;
      nav.nav = nav_from(s.imu);
      run.nav.push_back(nav.nav);
      sink.consume(nav);
    }
  }
  OutputRecord d;
  d.kind = RecordKind::kDiagnostics;
  d.diag.n_sources = 1;
  std::strncpy(d.diag.sources[0].name, "replay", kStreamNameLen);
  d.diag.sources[0].records_in = 42;
  sink.consume(d);
  sink.stop();
  EXPECT_EQ(sink.errors(), 0u);
}

TEST(Recorder, NavHeaderStartsWithTheAslColumnsAndWgs84) {
  RecordedRun run;
  record(test::data_dir() / "broad" / "02_undisturbed_slow_rotation_B", 0.5, run);
  const std::string nav = read_text(run.dir.path() / "rec" / "nav0" / "data.csv");
  const std::string expected =
      "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
      "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],lat [deg],lon [deg],alt [m]";
  EXPECT_EQ(nav.substr(0, expected.size()), expected);
  EXPECT_NE(nav.find(",ekf,"), std::string::npos);
  const std::string diag = read_text(run.dir.path() / "rec" / "diagnostics0" / "data.csv");
  EXPECT_NE(diag.find("replay:42/"), std::string::npos) << diag;
  EXPECT_EQ(read_text(run.dir.path() / "rec" / "config.toml"), "[runtime]\nrate_hz = 100\n");
}

// Records one NavState with a raw = false recorder into `dir`; returns its nav0/data.csv.
std::string record_one_nav(const TempDir& dir, const NavState& nav) {
  RecorderSink sink;
  const toml::table o{{"path", dir.path().string()}, {"raw", false}};
  EXPECT_TRUE(sink.configure(PluginConfig{o, "recorder", "", {}}).is_ok());
  EXPECT_EQ(sink.wanted_kinds() & kind_bit(RecordKind::kImu), 0u);
  EXPECT_TRUE(sink.start().is_ok());
  sink.consume(test::output_of(nav));
  sink.stop();
  return read_text(dir.path() / "nav0" / "data.csv");
}

TEST(Recorder, UnknownValuesAreLeftEmpty) {
  TempDir dir;
  NavState n;
  n.t_ns = 7;  // p, v, lat/lon/alt are NaN by default
  const std::string nav = record_one_nav(dir, n);
  const std::string row = nav.substr(nav.find('\n') + 1);
  EXPECT_EQ(row.substr(0, 14), "7,,,,1,0,0,0,,") << row;
  // The ABI 5 columns at the end: MSL height, height above take-off, its variance, wind N/E
  // unknown (empty), no reset yet; then ABI 6's alignment (none, nothing waited for) and local position.
  EXPECT_EQ(row.substr(row.size() - 17), ",,,,,,0,0,0x0,,,\n") << row;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "imu0"));
}

TEST(Recorder, Abi5FieldsAreTheLastColumnsWithTheirUnitsAndReadBackByName) {
  TempDir dir;
  NavState n;
  n.t_ns = 5;
  n.alt_msl_m = 512.25;
  n.height_above_takeoff_m = 12.5;
  n.height_above_takeoff_var_m2 = 0.04;
  n.wind_ned_m_s = {3.5, -1.25, 0.0};
  n.reset_counter = 7;
  n.odom_ned_m = {1.5, -0.25, 0.125};  // ABI 6: the local position, after the ABI 5 columns
  n.failover_reason = 2;
  n.validity = kNavAttitudeValid;  // so insd-eval's reader keeps the row
  n.alignment = static_cast<std::uint8_t>(AlignmentKind::kGravityAveraged);  // ABI 6
  n.alignment_wait = kAlignWaitGnss;
  const std::string nav = record_one_nav(dir, n);
  const std::string header = nav.substr(0, nav.find('\n') + 1);
  // The older columns keep their places (failover_reason was last), the new ones follow.
  const std::string tail =
      ",failover_reason [],alt_msl [m],height_above_takeoff [m],var_height_above_takeoff [m^2],wind_n [m s^-1],"
      "wind_e [m s^-1],reset_counter [],alignment [],alignment_wait [hex],odom_x [m],odom_y [m],odom_z [m]\n";
  ASSERT_GE(header.size(), tail.size());
  EXPECT_EQ(header.substr(header.size() - tail.size()), tail) << header;
  const std::string row = nav.substr(header.size());
  // validity, failover_reason, then ABI 5, then ABI 6's alignment and local position
  const std::string values = ",0x1,2,512.25,12.5,0.04,3.5,-1.25,7,2,0x1,1.5,-0.25,0.125\n";
  ASSERT_GE(row.size(), values.size());
  EXPECT_EQ(row.substr(row.size() - values.size()), values) << row;
  // insd-eval's reader finds the height by its name.
  const eval::Recording rec = eval::read_recording(dir.path());
  ASSERT_EQ(rec.track.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.track.samples()[0].height_above_takeoff_m, 12.5);
  EXPECT_DOUBLE_EQ(rec.track.samples()[0].odom_ned_m[1], -0.25);
}

TEST(Recorder, ReplayingARecordingGivesTheSameSensorDataAndTruth) {
  const auto data = test::data_dir() / "nav" / "gnss_ins_sim_mid_accuracy";
  RecordedRun run;
  SiteInfo site = asl::site_info_of(asl::read_dataset_info(data));
  record(data, 30.0, run, site);
  const FakeSourceContext again = replay(run.dir.path() / "rec", 1e6);
  ASSERT_EQ(again.records.size(), run.input.size());
  std::size_t gnss = 0;
  for (std::size_t i = 0; i < run.input.size(); ++i) {
    const SensorRecord& a = run.input[i];
    const SensorRecord& b = again.records[i];
    ASSERT_EQ(a.kind, b.kind) << i;
    if (a.kind == RecordKind::kGnss) {
      // Regenerated NMEA: the same fix to the sentence's resolution.
      ++gnss;
      EXPECT_EQ(a.gnss.t_ns, b.gnss.t_ns);
      EXPECT_NEAR(a.gnss.lat_deg, b.gnss.lat_deg, 1e-9);
      EXPECT_NEAR(a.gnss.lon_deg, b.gnss.lon_deg, 1e-9);
      EXPECT_DOUBLE_EQ(a.gnss.alt_msl_m, b.gnss.alt_msl_m);
      EXPECT_NEAR(a.gnss.speed_m_s, b.gnss.speed_m_s, 1e-12);
      EXPECT_EQ(a.gnss.utc_ns, b.gnss.utc_ns);
      EXPECT_EQ(a.gnss.fix_type, b.gnss.fix_type);
    } else {
      ASSERT_EQ(test::value_bytes(a), test::value_bytes(b)) << "record " << i;  // bit-identical
    }
  }
  EXPECT_GT(gnss, 250u);
  const asl::DatasetInfo info = asl::read_dataset_info(run.dir.path() / "rec");
  EXPECT_EQ(info.body_frame, BodyFrame::kFrd);
  EXPECT_EQ(info.world_frame, asl::WorldFrame::kNed);
  EXPECT_EQ(info.truth, asl::TruthKind::kNavigation);
  EXPECT_DOUBLE_EQ(info.origin_lat_deg, 32.0);
  EXPECT_NEAR(info.imu_rate_hz, 100.0, 1e-6);
  EXPECT_NEAR(info.magnetic_declination_deg, -6.544, 1e-12);
}

// A replay's estimator must model the receiver as the live run's did: the source's GNSS wander
// goes into dataset.toml and comes back as the replay's site; a source that states none (NaveGo's
// white receivers) leaves it out, so the replay stays white.
TEST(Recorder, TheSourcesGnssWanderReadsBackAsTheReplaysSite) {
  const auto data = test::data_dir() / "nav" / "gnss_ins_sim_mid_accuracy";
  SiteInfo site = asl::site_info_of(asl::read_dataset_info(data));
  ASSERT_FALSE(std::isfinite(site.gnss_error_tau_s));  // the shared drive states none
  RecordedRun white;
  record(data, 2.0, white, site);
  const SiteInfo white_again = asl::site_info_of(asl::read_dataset_info(white.dir.path() / "rec"));
  EXPECT_FALSE(std::isfinite(white_again.gnss_error_tau_s));
  EXPECT_FALSE(std::isfinite(white_again.gnss_error_sigma_m));

  site.gnss_error_tau_s = 60.0;
  site.gnss_error_sigma_m = 2.5;
  RecordedRun wandering;
  record(data, 2.0, wandering, site);
  const SiteInfo again = asl::site_info_of(asl::read_dataset_info(wandering.dir.path() / "rec"));
  EXPECT_DOUBLE_EQ(again.gnss_error_tau_s, 60.0);
  EXPECT_DOUBLE_EQ(again.gnss_error_sigma_m, 2.5);
}

TEST(Recorder, NavigationOutputReadsBackExactlyForScoring) {
  RecordedRun run;
  record(test::data_dir() / "broad" / "02_undisturbed_slow_rotation_B", 2.0, run);
  const eval::Recording rec = eval::read_recording(run.dir.path() / "rec");
  ASSERT_EQ(rec.track.size(), run.nav.size());
  for (std::size_t i = 0; i < run.nav.size(); ++i) {
    const eval::EstimateSample& s = rec.track.samples()[i];
    ASSERT_EQ(s.t_ns, run.nav[i].t_ns);
    ASSERT_EQ(s.q_nb, run.nav[i].q_nb);  // shortest round-trip text: exact
    ASSERT_EQ(s.lla[0], run.nav[i].lat_deg);
    ASSERT_EQ(s.att_var_rad2, run.nav[i].att_var_rad2);
  }
  EXPECT_EQ(rec.imu.size(), run.nav.size());
  EXPECT_EQ(rec.info.body_frame, BodyFrame::kFrd);  // the default site: FRD
}

// A small data set with a barometer: IMU rows and baro0/data.csv in the documented form, one
// row with the (optional) temperature unknown.
std::filesystem::path baro_data_set(const TempDir& dir) {
  dir.write("baro_set/imu0/data.csv",
            "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
            "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
            "1000000000,0.01,0,0,0,0,-9.81\n1010000000,0.01,0,0,0,0,-9.81\n1020000000,0.01,0,0,0,0,-9.81\n"
            "1030000000,0.01,0,0,0,0,-9.81\n1040000000,0.01,0,0,0,0,-9.81\n");
  dir.write("baro_set/baro0/data.csv",
            "#timestamp [ns],pressure [Pa],temperature [degC]\n"
            "1005000000,100653.27,25.08\n1025000000,100009.125,\n1045000000,91910.0,-21.3\n");
  return dir.path() / "baro_set";
}

TEST(Recorder, ReplayReadsBaro0AndARecordingOfItReplaysBitIdentical) {
  TempDir dir;
  const FakeSourceContext first = replay(baro_data_set(dir), 1e6);
  std::vector<BaroSample> baro;
  for (const SensorRecord& r : first.records)
    if (r.kind == RecordKind::kBaro) baro.push_back(r.baro);
  ASSERT_EQ(baro.size(), 3u);
  EXPECT_EQ(baro[0].t_ns, 1005000000);
  EXPECT_EQ(baro[0].pressure_pa, 100653.27);
  EXPECT_EQ(baro[0].temperature_degc, 25.08);
  EXPECT_TRUE(std::isnan(baro[1].temperature_degc)) << "an empty field is unknown";
  EXPECT_EQ(baro[2].counter, 2u);
  EXPECT_EQ(first.records[1].kind, RecordKind::kBaro) << "merged in time order between the IMU rows";

  RecorderSink sink;
  const toml::table o{{"path", (dir.path() / "rec").string()}, {"raw", true}};
  ASSERT_TRUE(sink.configure(PluginConfig{o, "recorder", "", {}}).is_ok());
  EXPECT_NE(sink.wanted_kinds() & kind_bit(RecordKind::kBaro), 0u);
  ASSERT_TRUE(sink.start().is_ok());
  for (const SensorRecord& r : first.records) sink.consume(as_output(r));
  sink.stop();
  EXPECT_EQ(sink.errors(), 0u);
  const std::string csv = read_text(dir.path() / "rec" / "baro0" / "data.csv");
  EXPECT_EQ(csv, "#timestamp [ns],pressure [Pa],temperature [degC]\n"
                 "1005000000,100653.27,25.08\n1025000000,100009.125,\n1045000000,91910,-21.3\n");

  const FakeSourceContext again = replay(dir.path() / "rec", 1e6);
  ASSERT_EQ(again.records.size(), first.records.size());
  for (std::size_t i = 0; i < first.records.size(); ++i)
    ASSERT_EQ(test::value_bytes(first.records[i]), test::value_bytes(again.records[i])) << "record " << i;
}

TEST(Recorder, ReplayLeavesBaro0OutWhenAskedTo) {
  TempDir dir;
  replay::ReplaySource src;
  const toml::table o{{"path", baro_data_set(dir).string()}, {"baro", false}};
  ASSERT_TRUE(src.configure(PluginConfig{o, "replay", "", {}}).is_ok());
  FakeSourceContext ctx;
  ASSERT_TRUE(src.run(ctx).is_ok());
  EXPECT_EQ(ctx.records.size(), 5u);
  for (const SensorRecord& r : ctx.records) EXPECT_EQ(r.kind, RecordKind::kImu);
}

TEST(Recorder, UnwritableFolderIsAStartError) {
  RecorderSink sink;
  const toml::table o{{"path", "/proc/insd-cannot-write-here"}};
  ASSERT_TRUE(sink.configure(PluginConfig{o, "recorder", "", {}}).is_ok());
  const Status st = sink.start();
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("/proc/insd-cannot-write-here"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace insd::recorder
