// The sink in this process, subscribers in other processes (insd-echo), over loopback only.
#include <csignal>
#include <map>
#include <set>

#include "dds_test_support.hpp"

namespace {

using namespace insd::dds::test;
using namespace std::chrono_literals;
using insd::OutputRecord;

std::int64_t stamp_of(const std::string& line) {
  std::size_t next = 0;
  const double sec = number_after(line, "\"stamp\":{\"sec\":", 0, &next);
  if (!std::isnan(sec)) {
    return static_cast<std::int64_t>(sec) * 1'000'000'000 +
           static_cast<std::int64_t>(number_after(line, "\"nanosec\":", next));
  }
  const auto at = line.find("\"utc_ns\":");
  return at == std::string::npos ? -1 : std::strtoll(line.c_str() + at + 9, nullptr, 10);
}

TEST(DdsLoopback, AnotherProcessReceivesEveryTopicWithIncreasingStampsAndRosValues) {
  const std::string ns = unique_namespace("all");
  auto sink = started_sink(sink_options(ns));
  constexpr int kSamples = 8;
  auto echo = spawn_echo({"--namespace", ns, "--json", "--count", std::to_string(kSamples), "--timeout", "40"});
  publish_until_done(*sink, {echo.get()}, 45s);
  ASSERT_TRUE(echo->wait_for(5s));
  EXPECT_TRUE(echo->succeeded()) << "insd-echo did not receive " << kSamples << " samples of every topic";

  std::map<std::string, std::vector<std::string>> by_topic;
  for (const auto& line : echo->lines()) {
    const std::string topic = json_topic(line);
    if (!topic.empty()) by_topic[topic].push_back(line);
  }
  for (const auto& info : insd::dds::topic_catalogue()) {
    const std::string name = "rt/" + ns + "/" + info.key;
    const auto& lines = by_topic[name];
    EXPECT_GE(lines.size(), static_cast<std::size_t>(kSamples)) << name;
    std::int64_t last = 0;
    for (const auto& l : lines) {
      const std::int64_t s = stamp_of(l);
      EXPECT_GT(s, last) << name << ": stamps must increase";
      last = s;
      // Stamps are CLOCK_REALTIME at acquisition: within a minute of now.
      EXPECT_LT(std::llabs(s - insd::dds::realtime_now_ns()), 60'000'000'000LL) << name;
    }
  }
  const auto& imu = by_topic["rt/" + ns + "/imu"];
  ASSERT_FALSE(imu.empty());
  // FRD specific force (0.1, 0.2, -9.81) is FLU (0.1, -0.2, +9.81); facing north is ROS yaw +90.
  EXPECT_DOUBLE_EQ(number_after(imu.back(), "\"linear_acceleration\":{\"x\":"), 0.1);
  EXPECT_NE(imu.back().find("\"y\":-0.2,\"z\":9.81"), std::string::npos) << imu.back();
  EXPECT_NEAR(number_after(imu.back(), "\"orientation\":{\"x\":0,\"y\":0,\"z\":"), std::sqrt(0.5), 1e-12);
  const auto& odom = by_topic["rt/" + ns + "/odom"];
  ASSERT_FALSE(odom.empty());
  // NED (10, 20, -3) is ENU (20, 10, 3).
  EXPECT_NE(odom.back().find("\"position\":{\"x\":20,\"y\":10,\"z\":3}"), std::string::npos) << odom.back();
  EXPECT_NE(odom.back().find("\"frame_id\":\"odom\""), std::string::npos);
  EXPECT_NE(odom.back().find("\"child_frame_id\":\"base_link\""), std::string::npos);
  const auto& mag = by_topic["rt/" + ns + "/mag"];
  ASSERT_FALSE(mag.empty());
  EXPECT_NEAR(number_after(mag.back(), "\"magnetic_field\":{\"x\":"), 20e-6, 1e-15);  // tesla
  const auto& fix = by_topic["rt/" + ns + "/navsat"];
  ASSERT_FALSE(fix.empty());
  EXPECT_DOUBLE_EQ(number_after(fix.back(), "\"latitude\":"), 48.1);
  EXPECT_DOUBLE_EQ(number_after(fix.back(), "\"position_covariance\":["), 16.0);  // (HDOP 1 x 4 m)^2
  EXPECT_EQ(sink->counts().write_failures, 0u);
}

TEST(DdsLoopback, DiscoveryShowsRosTopicAndTypeNamesToAnotherProcess) {
  const std::string ns = unique_namespace("disc");
  auto sink = started_sink(sink_options(ns));
  auto list = spawn_echo({"--namespace", ns, "--list", "--json", "--count", "7", "--timeout", "30"});
  ASSERT_TRUE(list->wait_for(35s));
  EXPECT_TRUE(list->succeeded());
  const auto lines = list->lines();
  const std::set<std::string> seen(lines.begin(), lines.end());
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"imu", "sensor_msgs::msg::dds_::Imu_"},
      {"mag", "sensor_msgs::msg::dds_::MagneticField_"},
      {"navsat", "sensor_msgs::msg::dds_::NavSatFix_"},
      {"odom", "nav_msgs::msg::dds_::Odometry_"},
      {"diagnostics", "diagnostic_msgs::msg::dds_::DiagnosticArray_"},
      {"nav_state", "insd::msg::NavState"},
      {"insd_diagnostics", "insd::msg::Diagnostics"},
  };
  for (const auto& [key, type] : expected) {
    const std::string line = "{\"topic\":\"rt/" + ns + "/" + key + "\",\"type\":\"" + type + "\"}";
    EXPECT_EQ(seen.count(line), 1u) << "missing " << line;
  }
}

}  // namespace
