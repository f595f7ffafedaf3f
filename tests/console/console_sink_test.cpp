// The console sink's status lines and its summary score, fed records directly.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "../support/built_plugin.hpp"
#include "../support/output_record.hpp"
#include "insd/console/console_sink.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::console {
namespace {

using navmath::deg_to_rad;

Status configure(ConsoleSink& sink, const std::string& text) {
  return test::configure_from_text(sink, text, "sink[0] console");
}

OutputRecord truth_record(std::int64_t t_ns, const Eigen::Quaterniond& q) {
  Truth truth{};
  truth.t_ns = t_ns;
  truth.q_nb = navmath::to_array(q);
  truth.flags = kTruthHasAttitude;
  return test::output_of(truth);
}

OutputRecord nav_record(std::int64_t t_ns, const Eigen::Quaterniond& q) {
  NavState nav{};
  nav.t_ns = t_ns;
  nav.q_nb = navmath::to_array(q);
  nav.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
  std::strncpy(nav.estimator, "complementary", kEstimatorNameLen);
  nav.validity = kNavAttitudeValid;
  return test::output_of(nav);
}

OutputRecord diag_record() { return test::output_of(Diagnostics{}); }

// A moving true attitude, and the estimate = truth rotated by `error` (applied in NED).
Eigen::Quaterniond true_attitude(int k) {
  return navmath::quat_from_euler(deg_to_rad(5.0 * std::sin(0.01 * k)),
                                  deg_to_rad(10.0 * std::cos(0.013 * k)), deg_to_rad(0.2 * k));
}

struct Summary {
  double attitude_rms_deg = 0.0, heading_rms_deg = 0.0, after_s = 0.0;
  long samples = -1;
};

// Parses the summary line the way a test script would; samples = -1 when it is missing.
Summary parse_summary(const std::string& out) {
  Summary s;
  const std::size_t at = out.find("summary: ");
  if (at == std::string::npos || out.back() != '\n') return s;
  if (std::sscanf(out.c_str() + at,
                  "summary: attitude_rms_deg=%lf heading_rms_deg=%lf samples=%ld after_s=%lf",
                  &s.attitude_rms_deg, &s.heading_rms_deg, &s.samples, &s.after_s) != 4) {
    s.samples = -1;
  }
  return s;
}

// Feeds 20 s at 100 Hz of truth then estimate; returns the printed text.
std::string run_with_error(ConsoleSink& sink, const Eigen::Quaterniond& error_ned,
                           long& expected_scored, double skip_s) {
  ::testing::internal::CaptureStdout();
  EXPECT_TRUE(sink.start().is_ok());
  const std::int64_t t0 = 1'000'000'000;
  expected_scored = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::int64_t t = t0 + k * 10'000'000LL;
    const Eigen::Quaterniond q = true_attitude(k);
    sink.consume(truth_record(t, q));
    sink.consume(nav_record(t, error_ned * q));
    if (k * 0.01 > skip_s + 1e-9) ++expected_scored;
    if (k % 100 == 99) sink.consume(diag_record());
  }
  sink.stop();
  return ::testing::internal::GetCapturedStdout();
}

TEST(ConsoleSink, ConstantTwoDegreeYawErrorScoresTwoDegreesHeadingRms) {
  ConsoleSink sink;
  ASSERT_TRUE(configure(sink, "skip_s = 5.0\n").is_ok());
  long expected = 0;
  const std::string out = run_with_error(
      sink, navmath::quat_from_euler(0.0, 0.0, deg_to_rad(2.0)), expected, 5.0);
  EXPECT_NE(out.find("heading_rms_deg=2.000 "), std::string::npos) << out;
  const Summary s = parse_summary(out);
  EXPECT_NEAR(s.heading_rms_deg, 2.0, 5e-4);
  EXPECT_NEAR(s.attitude_rms_deg, 2.0, 5e-4);
  EXPECT_EQ(s.samples, expected);
  EXPECT_EQ(s.after_s, 5.0);
}

TEST(ConsoleSink, TiltErrorCountsInAttitudeButNotHeading) {
  ConsoleSink sink;
  ASSERT_TRUE(configure(sink, "skip_s = 0.0\n").is_ok());
  ::testing::internal::CaptureStdout();
  const Eigen::Quaterniond q_true = navmath::quat_from_euler(0.0, 0.0, deg_to_rad(40.0));
  const Eigen::Quaterniond q_nav = navmath::quat_from_euler(deg_to_rad(3.0), 0.0, deg_to_rad(40.0));
  for (int k = 0; k < 100; ++k) {
    sink.consume(truth_record(k * 10'000'000LL, q_true));
    sink.consume(nav_record(k * 10'000'000LL, q_nav));
  }
  sink.stop();
  const Summary s = parse_summary(::testing::internal::GetCapturedStdout());
  EXPECT_NEAR(s.attitude_rms_deg, 3.0, 5e-4);
  EXPECT_NEAR(s.heading_rms_deg, 0.0, 5e-4);
  EXPECT_EQ(s.samples, 99);  // the first estimate is at 0 s, not after it
}

TEST(ConsoleSink, AlignmentWindowIsLeftOutOfTheScore) {
  ConsoleSink sink;
  ASSERT_TRUE(configure(sink, "skip_s = 5.0\n").is_ok());
  ::testing::internal::CaptureStdout();
  for (int k = 0; k < 1000; ++k) {
    const std::int64_t t = k * 10'000'000LL;
    const double err_deg = k * 0.01 <= 5.0 ? 30.0 : 1.0;  // large while aligning, then 1 deg
    const Eigen::Quaterniond q = true_attitude(k);
    sink.consume(truth_record(t, q));
    sink.consume(nav_record(t, navmath::quat_from_euler(0.0, 0.0, deg_to_rad(err_deg)) * q));
  }
  sink.stop();
  const Summary s = parse_summary(::testing::internal::GetCapturedStdout());
  EXPECT_NEAR(s.heading_rms_deg, 1.0, 5e-4);
}

TEST(ConsoleSink, EstimatesWithoutTheirTruthAreNotScored) {
  ConsoleSink exact;
  ASSERT_TRUE(configure(exact, "skip_s = 0.0\n").is_ok());
  ConsoleSink lenient;
  ASSERT_TRUE(configure(lenient, "skip_s = 0.0\ntruth_max_age_ms = 20.0\n").is_ok());
  ::testing::internal::CaptureStdout();
  for (int k = 0; k < 50; ++k) {
    const Eigen::Quaterniond q = true_attitude(k);
    for (ConsoleSink* s : {&exact, &lenient}) {
      s->consume(truth_record(k * 10'000'000LL, q));
      s->consume(nav_record(k * 10'000'000LL + 5'000'000, q));  // 5 ms off
    }
  }
  exact.stop();
  lenient.stop();
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(exact.score().samples, 0u);
  EXPECT_EQ(lenient.score().samples, 49u);
  EXPECT_NE(out.find("summary: attitude_rms_deg=nan heading_rms_deg=nan samples=0"), std::string::npos) << out;
}

TEST(ConsoleSink, StatusLineShowsAttitudePositionDeadlinesDropsAndError) {
  ConsoleSink sink;
  ASSERT_TRUE(configure(sink, "").is_ok());
  const Eigen::Quaterniond q_true = navmath::quat_from_euler(deg_to_rad(1.5), deg_to_rad(-2.25), deg_to_rad(75.0));
  const Eigen::Quaterniond q_nav = navmath::quat_from_euler(deg_to_rad(1.5), deg_to_rad(-2.25), deg_to_rad(76.0));
  OutputRecord nav = nav_record(3'500'000'000, q_nav);
  nav.nav.validity |= kNavPositionValid | kNavVelocityValid;
  nav.nav.p_ned_m = {12.5, -3.25, 0.5};
  nav.nav.v_ned_m_s = {1.5, 0.25, 0.0};
  OutputRecord first = nav_record(1'000'000'000, q_nav);
  OutputRecord diag = diag_record();
  diag.diag.deadline.wake_mean_ns = 12'000;
  diag.diag.deadline.wake_max_ns = 85'000;
  diag.diag.deadline.exec_mean_ns = 3'000;
  diag.diag.deadline.exec_max_ns = 20'000;
  diag.diag.deadline.misses = 4;
  diag.diag.n_sources = 2;
  diag.diag.sources[0].dropped = 5;
  diag.diag.sources[1].dropped = 2;
  diag.diag.n_sinks = 1;
  diag.diag.sinks[0].dropped = 1;

  ::testing::internal::CaptureStdout();
  sink.consume(first);
  sink.consume(truth_record(3'500'000'000, q_true));
  sink.consume(nav);
  sink.consume(diag);
  const std::string line = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(line.find("t=2.50 "), std::string::npos) << line;
  EXPECT_NE(line.find("est=complementary "), std::string::npos) << line;
  EXPECT_NE(line.find("rpy_deg=1.50,-2.25,76.00 "), std::string::npos) << line;
  EXPECT_NE(line.find("ned_m=12.50,-3.25,0.50 "), std::string::npos) << line;
  EXPECT_NE(line.find("vel_m_s=1.50,0.25,0.00 "), std::string::npos) << line;
  EXPECT_NE(line.find("wake_us=12/85 exec_us=3/20 misses=4 drops=8"), std::string::npos) << line;
  EXPECT_NE(line.find("att_err_deg=1.00 hdg_err_deg=1.00"), std::string::npos) << line;
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
}

TEST(ConsoleSink, StatusLineMarksUnknownPositionAndVelocity) {
  ConsoleSink sink;
  ASSERT_TRUE(configure(sink, "").is_ok());
  ::testing::internal::CaptureStdout();
  sink.consume(nav_record(0, Eigen::Quaterniond::Identity()));
  sink.consume(diag_record());
  const std::string line = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(line.find("ned_m=- vel_m_s=-"), std::string::npos) << line;
  EXPECT_EQ(line.find("att_err_deg"), std::string::npos) << line;  // no truth: no error shown
}

TEST(ConsoleSink, StatusLineSaysHowItAlignedOrWhatItWaitsFor) {
  ConsoleSink sink;
  ASSERT_TRUE(configure(sink, "").is_ok());
  OutputRecord waiting = nav_record(0, Eigen::Quaterniond::Identity());
  waiting.nav.alignment_wait = kAlignWaitGnss | kAlignWaitHeading;
  OutputRecord aligned = nav_record(1'000'000'000, Eigen::Quaterniond::Identity());
  aligned.nav.alignment = static_cast<std::uint8_t>(AlignmentKind::kGravityAveraged);
  ::testing::internal::CaptureStdout();
  sink.consume(waiting);
  sink.consume(diag_record());
  sink.consume(aligned);
  sink.consume(diag_record());
  const std::string lines = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(lines.find(" align=none wait=gnss+heading wake_us="), std::string::npos) << lines;
  EXPECT_NE(lines.find(" align=gravity_averaged wake_us="), std::string::npos) << lines;
}

TEST(ConsoleSink, EveryNAndQuietThinTheStatusLines) {
  ConsoleSink every3, quiet;
  ASSERT_TRUE(configure(every3, "every_n = 3\n").is_ok());
  ASSERT_TRUE(configure(quiet, "quiet = true\n").is_ok());
  ::testing::internal::CaptureStdout();
  for (int i = 0; i < 6; ++i) every3.consume(diag_record());
  const std::string thinned = ::testing::internal::GetCapturedStdout();
  ::testing::internal::CaptureStdout();
  for (int i = 0; i < 6; ++i) quiet.consume(diag_record());
  quiet.stop();
  quiet.stop();  // a second stop does not print a second summary
  const std::string only_summary = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(std::count(thinned.begin(), thinned.end(), '\n'), 2);
  EXPECT_EQ(only_summary.rfind("summary: ", 0), 0u) << only_summary;
  EXPECT_EQ(std::count(only_summary.begin(), only_summary.end(), '\n'), 1);
}

TEST(ConsoleSink, WantsNavTruthAndDiagnosticsOnly) {
  ConsoleSink sink;
  EXPECT_EQ(sink.wanted_kinds(), kind_bit(RecordKind::kNav) | kind_bit(RecordKind::kTruth) |
                                     kind_bit(RecordKind::kDiagnostics));
}

TEST(ConsoleSink, RejectsEveryNBelowOne) {
  ConsoleSink sink;
  EXPECT_FALSE(configure(sink, "every_n = 0\n").is_ok());
}

TEST(ConsolePlugin, BuiltLibraryExportsTheConsoleSinkDescriptor) {
  if (std::getenv("INSD_PLUGIN_PATH") == nullptr) GTEST_SKIP() << "INSD_PLUGIN_PATH not set (run through ctest)";
  const test::BuiltPlugin plugin("console");
  const PluginDescriptor* d = plugin.descriptor;
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(std::string(d->name), "console");
  EXPECT_EQ(d->kind, PluginKind::kSink);
  EXPECT_EQ(d->options.size, std::size(kConsoleOptions));
  d->destroy(d->create());
}

}  // namespace
}  // namespace insd::console
