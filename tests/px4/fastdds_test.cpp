// insd's px4_dds sink (Cyclone DDS) -> px4-fastdds-echo (Fast DDS, types from fastddsgen) on the
// loopback interface: every sample arrives with the values sent. For that the topic names, the
// type names, the QoS (a best-effort volatile keep-last reader, as PX4's) and the XCDR1 layout
// must all match; any mismatch shows up as no match, no data, or wrong numbers.
#include <cinttypes>
#include <cstdio>
#include <sstream>

#include "insd/px4/px4_messages.hpp"
#include "px4_test_support.hpp"

namespace insd::px4 {
namespace {

using namespace std::chrono_literals;
using dds::test::Child;
using test::nav_at;

std::string echo_binary() { return dds::test::env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/px4-fastdds-echo"; }

// The lines px4-fastdds-echo prints, from the values insd meant to send (its format, %a floats).
std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}
template <std::size_t N>
void put(std::ostringstream& o, const float (&a)[N]) {
  for (const float v : a) o << ' ' << hex(static_cast<double>(v));
}
// Without the two timestamps (checked separately: the sink takes "now" itself).
std::string expected_odom(const px4_msgs_msg_dds__VehicleOdometry_& m) {
  std::ostringstream o;
  o << unsigned{m.pose_frame};
  put(o, m.position);
  put(o, m.q);
  o << ' ' << unsigned{m.velocity_frame};
  put(o, m.velocity);
  put(o, m.angular_velocity);
  put(o, m.position_variance);
  put(o, m.orientation_variance);
  put(o, m.velocity_variance);
  o << ' ' << unsigned{m.reset_counter} << ' ' << int{m.quality};
  return o.str();
}
std::string expected_agp(const px4_msgs_msg_dds__AuxGlobalPosition_& m) {
  std::ostringstream o;
  o << unsigned{m.id} << ' ' << unsigned{m.source} << ' ' << hex(m.lat) << ' ' << hex(m.lon) << ' '
    << hex(static_cast<double>(m.alt)) << ' ' << hex(static_cast<double>(m.eph)) << ' '
    << hex(static_cast<double>(m.epv)) << ' ' << unsigned{m.lat_lon_reset_counter};
  return o.str();
}

struct Received {
  std::uint64_t timestamp = 0, timestamp_sample = 0;
  std::string rest;
};
// "<kind> <ts> <ts_sample> <rest>" lines of one kind.
std::vector<Received> received(const std::vector<std::string>& lines, const std::string& kind) {
  std::vector<Received> out;
  for (const std::string& l : lines) {
    if (l.rfind(kind + " ", 0) != 0) continue;
    std::istringstream in(l.substr(kind.size() + 1));
    Received r;
    in >> r.timestamp >> r.timestamp_sample;
    std::getline(in >> std::ws, r.rest);
    out.push_back(r);
  }
  return out;
}

// The flight the issue names, one estimate per 20 ms: a 90 deg yaw, a 30 deg roll, a climb, a
// GNSS outage whose position variance grows, a failover that steps the reset counter, and an
// estimate with no velocity or position (NaN on the wire).
std::vector<NavState> flight(std::int64_t t0_ns) {
  std::vector<NavState> out;
  for (int i = 0; i < 150; ++i) {
    const double yaw = i < 30 ? 3.0 * i : 90.0;
    const double roll = i >= 30 && i < 60 ? (i - 30) : (i >= 60 ? 30.0 : 0.0);
    NavState n = nav_at(t0_ns + std::int64_t{i} * 20'000'000, yaw, 0.0, roll, i >= 60 ? 2.5 : 0.0);
    n.p_ned_m[2] = -10.0 - 0.05 * i;
    if (i >= 80 && i < 110) {  // GNSS outage: dead reckoning, variances growing
      n.health |= kHealthDeadReckoning;
      const double grow = 1.0 + 0.5 * (i - 80);
      n.pos_var_m2 = {1.0 * grow, 2.25 * grow, 4.0 * grow};
      n.vel_var_m2_s2 = {0.01 * grow, 0.02 * grow, 0.04 * grow};
    }
    if (i >= 120) {  // failover to the fallback: the stage steps the counter once
      n.active = 1;
      n.reset_counter = 1;
    }
    if (i == 140) n.validity = kNavAttitudeValid;  // heading, velocity and position lost
    out.push_back(n);
  }
  return out;
}

TEST(Px4FastDds, EverySampleArrivesWithTheValuesSent) {
  const std::string ns = dds::test::unique_namespace("px4");
  auto sink = test::started_px4_sink(test::px4_options(ns));
  auto echo = dds::test::spawn_process(
      {echo_binary(), "--domain", std::to_string(dds::test::test_domain()), "--namespace", ns}, true);

  // Both sides matched (Cyclone's writers saw the readers; Fast DDS's readers saw the writers),
  // or a best-effort sample could leave before the reader knows its writer.
  const auto until = std::chrono::steady_clock::now() + 30s;
  auto matched_both = [&] {
    int readers_matched = 0;
    for (const std::string& l : echo->lines()) readers_matched += l.rfind("matched ", 0) == 0 ? 1 : 0;
    return readers_matched >= 2 && sink->matched_subscriptions(Px4TopicId::kVisualOdometry) == 1 &&
           sink->matched_subscriptions(Px4TopicId::kAuxGlobalPosition) == 1;
  };
  while (!matched_both() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(matched_both()) << "Fast DDS and Cyclone did not match; echo stderr: "
                              << (echo->error_lines().empty() ? "" : echo->error_lines().front());
  for (const std::string& l : echo->lines()) {
    if (l.rfind("matched ", 0) == 0) {
      EXPECT_NE(l.find("rt/" + ns + "/fmu/in/"), std::string::npos) << l;
    }
  }

  const std::vector<NavState> sent = flight(dds::monotonic_now_ns());
  const auto before_us = static_cast<std::uint64_t>(dds::realtime_now_ns() / 1000);
  for (const NavState& n : sent) {
    sink->consume(test::record_of(n));
    std::this_thread::sleep_for(2ms);  // best effort on loopback: pace like a 500 Hz stream
  }
  const auto after_us = static_cast<std::uint64_t>(dds::realtime_now_ns() / 1000);
  std::size_t agp_sent = 0;
  for (const NavState& n : sent) agp_sent += (n.validity & kNavPositionValid) != 0 ? 1 : 0;
  const auto wait_end = std::chrono::steady_clock::now() + 10s;
  while ((received(echo->lines(), "odom").size() < sent.size() || received(echo->lines(), "agp").size() < agp_sent) &&
         std::chrono::steady_clock::now() < wait_end) {
    std::this_thread::sleep_for(20ms);
  }
  echo->interrupt_and_wait();
  EXPECT_TRUE(echo->succeeded());
  const std::vector<std::string> lines = echo->lines();
  const auto odom = received(lines, "odom");
  const auto agp = received(lines, "agp");
  ASSERT_EQ(odom.size(), sent.size()) << "every VehicleOdometry sample, in order";
  ASSERT_EQ(agp.size(), agp_sent) << "every AuxGlobalPosition sample with a position";
  EXPECT_EQ(sink->counts().write_failures, 0u);

  dds::UtcClock clock;
  clock.refresh_realtime();
  std::size_t a = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    px4_msgs_msg_dds__VehicleOdometry_ m{};
    fill_vehicle_odometry(sent[i], 0, 0, m);
    EXPECT_EQ(odom[i].rest, expected_odom(m));
    // timestamp: when it was sent, in realtime microseconds; timestamp_sample: the estimate's
    // own time in the same clock (within the clock offset's read-out jitter).
    EXPECT_GE(odom[i].timestamp, before_us);
    EXPECT_LE(odom[i].timestamp, after_us);
    const std::uint64_t sample_us = agent_time_us(clock, sent[i].t_ns);
    EXPECT_LE(std::max(odom[i].timestamp_sample, sample_us) - std::min(odom[i].timestamp_sample, sample_us), 50u);
    if ((sent[i].validity & kNavPositionValid) != 0) {
      px4_msgs_msg_dds__AuxGlobalPosition_ g{};
      ASSERT_TRUE(fill_aux_global_position(sent[i], 0, 0, 1, g));
      EXPECT_EQ(agp[a].rest, expected_agp(g));
      EXPECT_EQ(agp[a].timestamp_sample, odom[i].timestamp_sample);
      ++a;
    }
  }

  // What the flight puts on the wire, read back from Fast DDS's side.
  auto field = [](const Received& r, int k) {  // k-th number after the timestamps
    std::istringstream in(r.rest);
    std::string w;
    for (int j = 0; j <= k; ++j) in >> w;
    return std::strtod(w.c_str(), nullptr);
  };
  // 0 pose_frame, 1-3 position, 4-7 q, 8 velocity_frame, 9-11 velocity, 12-14 rate,
  // 15-17 position variance, 18-20 orientation variance, 21-23 velocity variance, 24 reset, 25 quality
  EXPECT_NEAR(field(odom[29], 4), std::cos(43.5 * test::kDeg), 1e-6);  // yaw 87 deg
  EXPECT_NEAR(field(odom[59], 5), std::sin(14.5 * test::kDeg) * std::cos(45.0 * test::kDeg), 1e-6);
  EXPECT_FLOAT_EQ(static_cast<float>(field(odom[70], 11)), -2.5f);  // climbing: up is -D
  for (std::size_t i = 81; i < 110; ++i) EXPECT_GT(field(odom[i], 15), field(odom[i - 1], 15)) << i;
  EXPECT_EQ(field(odom[100], 25), 25.0);  // dead reckoning
  EXPECT_EQ(field(odom[119], 24), 0.0);
  EXPECT_EQ(field(odom[120], 24), 1.0);  // the failover's reset
  EXPECT_EQ(field(odom[120], 25), 75.0);
  EXPECT_EQ(field(odom[140], 0), double{kPoseFrameFrd});
  EXPECT_TRUE(std::isnan(field(odom[140], 1)));
  EXPECT_TRUE(std::isnan(field(odom[140], 9)));
  EXPECT_FALSE(std::isnan(field(odom[140], 4)));
}

}  // namespace
}  // namespace insd::px4
