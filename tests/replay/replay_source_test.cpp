#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../eval/temp_dir.hpp"
#include "fake_source_context.hpp"
#include "run_replay.hpp"
#include "record_bytes.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/replay/replay_source.hpp"

namespace insd::replay {
namespace {

using test::FakeSourceContext;
using test::run_replay;
using test::TempDir;

std::string broad02() { return (test::data_dir() / "broad" / "02_undisturbed_slow_rotation_B").string(); }
std::string navego() { return (test::data_dir() / "nav" / "navego_synthetic_adis16405").string(); }
std::string gnss_ins_sim() { return (test::data_dir() / "nav" / "gnss_ins_sim_mid_accuracy").string(); }

Status configure(ReplaySource& src, toml::table options) {
  return src.configure(PluginConfig{options, "source[0] replay", "", {}});
}

std::size_t count(const FakeSourceContext& ctx, RecordKind k) {
  return static_cast<std::size_t>(std::count_if(ctx.records.begin(), ctx.records.end(),
                                                [k](const SensorRecord& r) { return r.kind == k; }));
}

TEST(ReplaySource, MaxSpeedIsLockstepAndPushesEveryStreamInTimestampOrder) {
  ReplaySource src;
  ASSERT_TRUE(configure(src, toml::table{{"path", broad02()}, {"speed", "max"}}).is_ok());
  EXPECT_TRUE(src.as_fast_as_possible());
  FakeSourceContext ctx;
  ASSERT_TRUE(src.run(ctx).is_ok());
  EXPECT_EQ(count(ctx, RecordKind::kImu), 53240u);
  EXPECT_EQ(count(ctx, RecordKind::kMag), 53240u);
  EXPECT_EQ(count(ctx, RecordKind::kTruth), 53240u);
  EXPECT_EQ(count(ctx, RecordKind::kGnss), 0u);
  for (std::size_t i = 1; i < ctx.records.size(); ++i) {
    ASSERT_LE(ctx.records[i - 1].t_ns(), ctx.records[i].t_ns()) << "record " << i;
  }
  EXPECT_EQ(ctx.records.front().t_ns(), 0);  // the data set's own clock
  EXPECT_EQ(ctx.records.front().imu.source_id, 3);
  EXPECT_EQ(ctx.watermark, ctx.records.back().t_ns());
  EXPECT_EQ(ctx.malformed, 0u);
}

TEST(ReplaySource, BroadTruthBecomesBodyToNedAndAgreesWithGravity) {
  const FakeSourceContext ctx = run_replay(toml::table{{"path", broad02()}, {"stop_s", 60.0}});
  // Not moving, the specific force points up: q_nb maps the accelerometer reading to NED "up"
  // (-D). Averaged over the still samples, since a hand-held sensor is never perfectly still.
  const ImuSample* last_imu = nullptr;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const SensorRecord& r : ctx.records) {
    if (r.kind == RecordKind::kImu) last_imu = &r.imu;
    if (r.kind != RecordKind::kTruth || last_imu == nullptr) continue;
    EXPECT_EQ(r.truth.flags & kTruthHasPosition, 0) << "BROAD's marker position is no navigation truth";
    if ((r.truth.flags & kTruthHasAttitude) == 0 || (r.truth.flags & kTruthMoving) != 0) continue;
    sum += navmath::to_eigen(r.truth.q_nb) * navmath::to_eigen(last_imu->accel_m_s2);
    ++n;
  }
  ASSERT_GT(n, 100);
  const Eigen::Vector3d mean = sum / n;
  EXPECT_NEAR(mean.z(), -9.81, 0.1);
  EXPECT_LT(mean.head<2>().norm(), 0.3);
}

TEST(ReplaySource, LostTruthKeepsNaNWithoutTheAttitudeFlag) {
  const FakeSourceContext ctx = run_replay(toml::table{{"path", broad02()}, {"stop_s", 1.0}});
  const auto it = std::find_if(ctx.records.begin(), ctx.records.end(),
                               [](const SensorRecord& r) { return r.kind == RecordKind::kTruth; });
  ASSERT_NE(it, ctx.records.end());
  EXPECT_EQ(it->truth.flags & kTruthHasAttitude, 0);  // the file starts with nan truth
  EXPECT_TRUE(std::isnan(it->truth.q_nb[0]));
}

TEST(ReplaySource, NmeaLogGoesThroughTheParserIntoFixes) {
  const FakeSourceContext ctx = run_replay(toml::table{{"path", navego()}, {"stop_s", 20.0}});
  std::vector<GnssFix> fixes;
  for (const auto& r : ctx.records)
    if (r.kind == RecordKind::kGnss) fixes.push_back(r.gnss);
  ASSERT_GE(fixes.size(), 95u);  // 5 Hz over 20 s
  EXPECT_LE(fixes.size(), 101u);
  EXPECT_EQ(fixes[0].t_ns, 50'000'000);
  EXPECT_EQ(fixes[0].fix_type, FixType::k3D);
  EXPECT_NEAR(fixes[0].lat_deg, -32.830774, 1e-3);
  EXPECT_NEAR(fixes[0].lon_deg, -68.792782, 1e-3);
  EXPECT_NE(fixes[0].flags & kGnssHasUtcDate, 0);
  EXPECT_EQ(ctx.malformed, 0u);
  const auto truth = std::find_if(ctx.records.begin(), ctx.records.end(),
                                  [](const SensorRecord& r) { return r.kind == RecordKind::kTruth; });
  ASSERT_NE(truth, ctx.records.end());
  EXPECT_NE(truth->truth.flags & kTruthHasPosition, 0);
  EXPECT_NE(truth->truth.flags & kTruthHasVelocity, 0);
}

TEST(ReplaySource, GnssOutageWindowsDropFixes) {
  toml::array outages;
  outages.push_back(toml::array{2.0, 4.0});
  const FakeSourceContext ctx =
      run_replay(toml::table{{"path", navego()}, {"stop_s", 6.0}, {"gnss_outages", outages}});
  std::size_t inside = 0, outside = 0;
  for (const auto& r : ctx.records) {
    if (r.kind != RecordKind::kGnss) continue;
    (r.gnss.t_ns >= 2'000'000'000 && r.gnss.t_ns <= 4'000'000'000 ? inside : outside) += 1;
  }
  EXPECT_EQ(inside, 0u);
  EXPECT_GE(outside, 18u);
}

TEST(ReplaySource, StartAndStopCutTheDataFromTheFirstImuSample) {
  const FakeSourceContext ctx = run_replay(toml::table{{"path", broad02()}, {"start_s", 1.0}, {"stop_s", 2.0}});
  EXPECT_GE(ctx.records.front().t_ns(), 1'000'000'000);
  EXPECT_LE(ctx.records.back().t_ns(), 2'000'000'000);
  EXPECT_NEAR(static_cast<double>(count(ctx, RecordKind::kImu)), 285.7, 1.5);
}

TEST(ReplaySource, AxisRemapRotatesEveryVectorAndTheTruth) {
  const toml::table base{{"path", gnss_ins_sim()}, {"stop_s", 2.0}};
  toml::table remapped = base;
  remapped.insert_or_assign("axis_remap", toml::array{0.0, 0.0, 90.0});
  const FakeSourceContext a = run_replay(base);
  const FakeSourceContext b = run_replay(remapped);
  ASSERT_EQ(a.records.size(), b.records.size());
  const Eigen::Matrix3d r = navmath::quat_from_euler(0.0, 0.0, M_PI / 2).toRotationMatrix();
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    const SensorRecord& x = a.records[i];
    const SensorRecord& y = b.records[i];
    ASSERT_EQ(x.kind, y.kind);
    if (x.kind == RecordKind::kImu) {
      const Eigen::Vector3d g = r * navmath::to_eigen(x.imu.gyro_rad_s);
      EXPECT_NEAR((g - navmath::to_eigen(y.imu.gyro_rad_s)).norm(), 0.0, 1e-12);
    } else if (x.kind == RecordKind::kMag) {
      const Eigen::Vector3d m = r * navmath::to_eigen(x.mag.mag_uT);
      EXPECT_NEAR((m - navmath::to_eigen(y.mag.mag_uT)).norm(), 0.0, 1e-9);
    } else if (x.kind == RecordKind::kTruth) {
      // The same world vector from either body frame.
      const Eigen::Vector3d v(0.3, -1.0, 2.0);
      const Eigen::Vector3d w1 = navmath::to_eigen(x.truth.q_nb) * v;
      const Eigen::Vector3d w2 = navmath::to_eigen(y.truth.q_nb) * (r * v);
      EXPECT_NEAR((w1 - w2).norm(), 0.0, 1e-9);
    }
  }
}

TEST(ReplaySource, AxisRemapMatrixMustBeARotation) {
  ReplaySource src;
  toml::array m{toml::array{1.0, 0.0, 0.0}, toml::array{0.0, 1.0, 0.0}, toml::array{0.0, 0.0, -1.0}};
  const Status st = configure(src, toml::table{{"path", broad02()}, {"axis_remap_matrix", m}});
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("not a rotation"), std::string::npos) << st.message();
}

TEST(ReplaySource, TwoMaxSpeedRunsAreBitIdentical) {
  const toml::table o{{"path", gnss_ins_sim()}, {"stop_s", 30.0}};
  const FakeSourceContext a = run_replay(o);
  const FakeSourceContext b = run_replay(o);
  ASSERT_EQ(a.records.size(), b.records.size());
  ASSERT_GT(a.records.size(), 3000u);
  std::size_t gnss = 0;
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    ASSERT_EQ(test::value_bytes(a.records[i]), test::value_bytes(b.records[i])) << "record " << i;
    gnss += a.records[i].kind == RecordKind::kGnss ? 1 : 0;
  }
  EXPECT_GT(gnss, 250u);
}

TEST(ReplaySource, SiteInfoComesFromDatasetToml) {
  ReplaySource src;
  ASSERT_TRUE(configure(src, toml::table{{"path", gnss_ins_sim()}}).is_ok());
  const SiteInfo s = src.site_info();
  EXPECT_NEAR(s.declination_rad, -6.544 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.field_ned_uT[0], 32.4290);
  EXPECT_DOUBLE_EQ(s.origin_lat_deg, 32.0);
  EXPECT_EQ(s.body_frame, BodyFrame::kFrd);
  ReplaySource broad;
  ASSERT_TRUE(configure(broad, toml::table{{"path", broad02()}}).is_ok());
  EXPECT_EQ(broad.site_info().body_frame, BodyFrame::kSensor);
}

TEST(ReplaySource, MissingFolderOrImuIsAConfigureErrorNamingIt) {
  ReplaySource src;
  Status st = configure(src, toml::table{{"path", "/nonexistent/data"}});
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("/nonexistent/data"), std::string::npos);
  TempDir d;
  st = configure(src, toml::table{{"path", d.path().string()}});
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("imu0/data.csv"), std::string::npos) << st.message();
}

constexpr const char* kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

TEST(ReplaySource, MalformedLineFailsTheRunNamingFileAndLine) {
  TempDir d;
  d.write("imu0/data.csv", std::string(kImuHeader) + "0,0,0,0,0,0,-9.8\n10,0,0,zz,0,0,-9.8\n");
  ReplaySource src;
  ASSERT_TRUE(configure(src, toml::table{{"path", d.path().string()}}).is_ok());
  FakeSourceContext ctx;
  const Status st = src.run(ctx);
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("imu0/data.csv:3"), std::string::npos) << st.message();
}

TEST(ReplaySource, NanAndBackwardTimestampsAreCountedAndSkipped) {
  TempDir d;
  d.write("imu0/data.csv", std::string(kImuHeader) +
                               "0,0,0,0,0,0,-9.8\nnan,0,0,0,0,0,-9.8\n20,0,0,0,0,0,-9.8\n10,0,0,0,0,0,-9.8\n"
                               "30,0,0,0,0,0,-9.8\n");
  d.write("gnss0/nmea.log", "5,$GPGGA,garbage*00\n");
  const FakeSourceContext ctx = run_replay(toml::table{{"path", d.path().string()}});
  EXPECT_EQ(count(ctx, RecordKind::kImu), 3u);
  EXPECT_EQ(ctx.malformed, 3u);  // nan, 10 after 20, and the bad sentence
}

TEST(ReplaySource, RealTimeReleasesAtTheDataRateWithMonotonicStamps) {
  TempDir d;
  std::string csv = kImuHeader;
  for (int i = 0; i < 30; ++i) csv += std::to_string(i * 10'000'000) + ",0,0,0,0,0,-9.8\n";  // 100 Hz, 0.29 s
  d.write("imu0/data.csv", csv);
  ReplaySource src;
  ASSERT_TRUE(configure(src, toml::table{{"path", d.path().string()}, {"speed", 1.0}}).is_ok());
  EXPECT_FALSE(src.as_fast_as_possible());
  FakeSourceContext ctx(false);
  const std::int64_t before = ctx.now_ns();
  ASSERT_TRUE(src.run(ctx).is_ok());
  const std::int64_t after = ctx.now_ns();
  ASSERT_EQ(ctx.records.size(), 30u);
  EXPECT_GE(after - before, 280'000'000);  // released at the data's timestamps, not at once
  EXPECT_GE(ctx.records.front().t_ns(), before);
  EXPECT_LE(ctx.records.back().t_ns(), after);
  for (std::size_t i = 1; i < ctx.records.size(); ++i) {
    EXPECT_EQ(ctx.records[i].t_ns() - ctx.records[i - 1].t_ns(), 10'000'000);  // the data's spacing
  }
}

TEST(ReplaySource, StopRequestEndsTheReplayEarly) {
  ReplaySource src;
  ASSERT_TRUE(configure(src, toml::table{{"path", broad02()}}).is_ok());
  FakeSourceContext ctx;
  ctx.stop_after = 100;
  ASSERT_TRUE(src.run(ctx).is_ok());
  EXPECT_EQ(ctx.records.size(), 100u);
}

}  // namespace
}  // namespace insd::replay
