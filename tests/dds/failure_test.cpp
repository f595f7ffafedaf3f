// A subscriber that is absent, late or stuck never holds the sink up for long, and what does not
// go out is counted. Bounds below are generous (ASan, a loaded 2-core machine): they tell
// "bounded by max_blocking_ms" from "blocked until the subscriber reads", not a speed target.
#include <csignal>

#include "dds_test_support.hpp"

namespace {

using namespace insd::dds::test;
using namespace std::chrono_literals;

// The longest single consume() while feeding `n` IMU records as fast as possible.
std::int64_t longest_consume_ns(insd::dds::DdsSink& sink, int n, std::uint32_t first) {
  std::int64_t longest = 0;
  for (int i = 0; i < n; ++i) {
    const std::int64_t t0 = mono_now_ns();
    sink.consume(imu_record(t0, first + static_cast<std::uint32_t>(i)));
    longest = std::max(longest, mono_now_ns() - t0);
  }
  return longest;
}

toml::table reliable_imu(const std::string& ns, int depth, const char* history = "keep_last") {
  toml::table o = sink_options(ns);
  o.insert("topics", toml::array{"imu"});
  o.insert("max_blocking_ms", 5.0);
  toml::table qos;
  qos.insert("imu", toml::table{{"reliability", "reliable"}, {"depth", depth}, {"history", history}});
  o.insert("qos", std::move(qos));
  return o;
}

TEST(DdsSinkFailure, NoSubscriberWritesEverythingWithoutWaiting) {
  auto sink = started_sink(reliable_imu(unique_namespace("none"), 10));
  const std::int64_t longest = longest_consume_ns(*sink, 2000, 0);
  EXPECT_EQ(sink->counts().written, 2000u);
  EXPECT_EQ(sink->counts().write_failures, 0u);
  EXPECT_LT(longest, 500'000'000) << "a write without any subscriber took " << longest << " ns";
}

TEST(DdsSinkFailure, LateSubscriberGetsOnlyNewSamples) {
  const std::string ns = unique_namespace("late");
  auto sink = started_sink(reliable_imu(ns, 10));
  longest_consume_ns(*sink, 300, 0);  // nobody listens yet
  const std::int64_t before_subscriber_ns = insd::dds::realtime_now_ns();
  auto echo = spawn_echo({"--namespace", ns, "--topic", "imu", "--json", "--count", "20", "--timeout", "40"});
  std::uint32_t i = 300;
  const auto end = std::chrono::steady_clock::now() + 45s;
  while (!echo->poll() && std::chrono::steady_clock::now() < end) {
    sink->consume(imu_record(mono_now_ns(), i++));
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(echo->succeeded());
  const auto lines = echo->lines();
  ASSERT_EQ(lines.size(), 20u);
  // Volatile durability: nothing from before the subscriber existed is replayed to it.
  const auto at = lines.front().find("\"sec\":");
  ASSERT_NE(at, std::string::npos);
  const std::int64_t sec = std::stoll(lines.front().substr(at + 6));
  EXPECT_GE(sec, before_subscriber_ns / 1'000'000'000);
  EXPECT_EQ(sink->counts().write_failures, 0u);
}

// Runs insd-echo as a reliable subscriber, lets it receive, then stops it dead (SIGSTOP: no reads,
// no acknowledgements) and feeds the sink `n` records as fast as it takes them.
struct StuckRun {
  std::uint64_t written = 0, failures = 0;
  std::int64_t longest_consume_ns = 0;
};
StuckRun run_with_stuck_subscriber(const char* history, int depth, int n) {
  const std::string ns = unique_namespace(std::string("stuck_") + history);
  auto sink = started_sink(reliable_imu(ns, depth, history));
  auto echo = spawn_echo({"--namespace", ns, "--topic", "imu", "--reliable", "--json", "--timeout", "60"});
  // 3 s of a 500 Hz stream, and on until the subscriber has printed a sample: discovery and
  // insd-echo's start take longer than 3 s on a loaded machine under a sanitizer (a deadline, well
  // inside insd-echo's own --timeout, not a pause).
  const auto start = std::chrono::steady_clock::now();
  std::uint32_t i = 0;
  for (; std::chrono::steady_clock::now() < start + 3s ||
         (std::chrono::steady_clock::now() < start + 40s && !echo->poll() && echo->lines().empty());
       ++i) {
    sink->consume(imu_record(mono_now_ns(), i));
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_FALSE(echo->poll()) << "insd-echo exited early";
  EXPECT_GT(echo->lines().size(), 0u) << "the subscriber never matched";
  EXPECT_EQ(kill(echo->pid, SIGSTOP), 0);
  const std::uint64_t written_before = sink->counts().written;
  const std::uint64_t failures_before = sink->counts().write_failures;
  StuckRun r;
  r.longest_consume_ns = longest_consume_ns(*sink, n, i);
  kill(echo->pid, SIGCONT);
  r.written = sink->counts().written - written_before;
  r.failures = sink->counts().write_failures - failures_before;
  std::printf("stuck subscriber, %s depth %d: %llu of %d dropped, longest consume %.2f ms\n", history, depth,
              static_cast<unsigned long long>(r.failures), n, static_cast<double>(r.longest_consume_ns) * 1e-6);
  return r;
}

TEST(DdsSinkFailure, StuckSubscriberWithKeepLastNeverHoldsTheSinkUp) {
  // ROS 2's default: the writer's history overwrites, so it never waits; what the stopped reader
  // misses is lost at the reader (insd-echo --stats shows the gaps), not at the sink.
  const StuckRun r = run_with_stuck_subscriber("keep_last", 10, 5000);
  EXPECT_EQ(r.written + r.failures, 5000u) << "every record is written or counted";
  EXPECT_LT(r.longest_consume_ns, 500'000'000);
}

TEST(DdsSinkFailure, StuckSubscriberWithKeepAllWaitsAtMostMaxBlockingThenDropsAndCounts) {
  // Unacknowledged samples fill the history; then a write waits up to max_blocking_ms (5 ms) and
  // fails. How many get through depends on Cyclone's writer-history bookkeeping (about 60 % in
  // runs here), so the test asserts what must hold: drops happen, each is counted, none is slow.
  const StuckRun r = run_with_stuck_subscriber("keep_all", 100, 1000);
  EXPECT_EQ(r.written + r.failures, 1000u);
  EXPECT_GT(r.failures, 0u);
  EXPECT_LT(r.longest_consume_ns, 500'000'000) << "a write waited far beyond max_blocking_ms";
}

TEST(DdsSinkConfig, RejectsUnknownTopicWithTheKnownOnes) {
  toml::table o = sink_options("x");
  o.insert("topics", toml::array{"imu", "bogus"});
  insd::dds::DdsSink sink;
  const insd::Status st = sink.configure({o, "sink[0] dds", "", {}});
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("bogus"), std::string::npos);
  EXPECT_NE(st.message().find("navsat"), std::string::npos);
}

TEST(DdsSinkConfig, DefaultsFollowRos2Profiles) {
  toml::table o = sink_options("x");
  insd::dds::DdsSink sink;
  ASSERT_TRUE(sink.configure({o, "sink[0] dds", "", {}}));
  const auto& q = sink.settings().qos;
  EXPECT_FALSE(q[static_cast<std::size_t>(insd::dds::TopicId::kImu)].reliable);  // sensor data
  EXPECT_EQ(q[static_cast<std::size_t>(insd::dds::TopicId::kImu)].depth, 5);
  EXPECT_TRUE(q[static_cast<std::size_t>(insd::dds::TopicId::kOdom)].reliable);  // default profile
  EXPECT_EQ(q[static_cast<std::size_t>(insd::dds::TopicId::kOdom)].depth, 10);
  EXPECT_EQ(sink.topic_name(insd::dds::TopicId::kOdom), "rt/x/odom");
  EXPECT_NE(sink.wanted_kinds() & insd::kind_bit(insd::RecordKind::kImu), 0u);
}

TEST(DdsSinkConfig, RejectsMissingCycloneConfigFile) {
  toml::table o = sink_options("x");
  o.insert_or_assign("cyclone_config", "/nonexistent/cyclone.xml");
  insd::dds::DdsSink sink;
  const insd::Status st = sink.configure({o, "sink[0] dds", "", {}});
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("/nonexistent/cyclone.xml"), std::string::npos);
}

}  // namespace
