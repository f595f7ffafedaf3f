// insd itself, as a user runs it: the security switch in its config file, and the promise that the
// network cannot change its behaviour because it subscribes to nothing (with every output,
// the autopilots' included, and nothing read from its MAVLink link). Skipped when insd (or the
// sim and complementary plugins) are not built.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "insd/mavlink/frame.hpp"
#include "insd/mavlink/messages.hpp"
#include "security_support.hpp"

namespace {

using namespace insd::dds::test;
using namespace std::chrono_literals;

// Everything a child process said, stdout and stderr.
std::vector<std::string> said(const Child& c) {
  auto all = c.lines();
  const auto err = c.error_lines();
  all.insert(all.end(), err.begin(), err.end());
  return all;
}

std::string insd_binary() { return env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/insd"; }

// A config of the simulated robot, complementary filter and dds sink in this test's namespace,
// with `security_table` (TOML lines) under [sink.security] when not empty.
std::string write_config(const std::string& tag, const std::string& ns, const std::string& security_table) {
  const std::string path = "/tmp/insd_dds_sec_" + tag + "_" + std::to_string(getpid()) + ".toml";
  std::ofstream out(path);
  out << service_config_text(ns);
  if (!security_table.empty()) out << "[sink.security]\n" << security_table;
  return path;
}

TEST(InsdDdsSecurity, ConfigSwitchPublishesNavStateToTheAuthorisedSubscriberOnly) {
  INSD_REQUIRE_PKI();
  if (!std::filesystem::exists(insd_binary())) GTEST_SKIP() << insd_binary() << " is not built";
  const std::string config = write_config("secure", pki().ns, "dir = \"" + pki().dir + "\"\nidentity = \"insd\"\n");
  auto service = spawn_process({insd_binary(), "--config", config, "--duration", "40"}, true);
  auto plain = spawn_secure_echo("", "", {"--timeout", "60"});
  auto echo = spawn_secure_echo(pki().dir, "subscriber", {"--count", "5", "--timeout", "30"});
  echo->wait_for(35s);
  plain->interrupt_and_wait();
  service->interrupt_and_wait();
  std::remove(config.c_str());
  ASSERT_TRUE(echo->succeeded()) << "the authorised subscriber got no nav_state from insd; insd said:\n"
                                 << [&] {
                                      std::string all;
                                      for (const auto& l : said(*service)) all += l + "\n";
                                      return all;
                                    }();
  const std::string topic = "rt/" + pki().ns + "/nav_state";
  int received = 0;
  for (const auto& l : echo->lines()) {
    if (json_topic(l) != topic) continue;
    ++received;
    EXPECT_NE(l.find("\"estimator\":\"complementary\""), std::string::npos) << l;
  }
  EXPECT_GE(received, 5);
  for (const auto& l : plain->lines()) EXPECT_NE(json_topic(l), topic) << "received without security: " << l;
  EXPECT_TRUE(any_line_has(said(*service), "with DDS Security")) << "insd did not say security is on";
}

TEST(InsdDdsSecurity, MissingSecurityFileStopsInsdBeforeItPublishesAndNamesTheFile) {
  INSD_REQUIRE_PKI();
  if (!std::filesystem::exists(insd_binary())) GTEST_SKIP() << insd_binary() << " is not built";
  const std::string config =
      write_config("missing", pki().ns, "dir = \"" + pki().dir + "\"\nidentity = \"nobody\"\n");
  auto check = spawn_process({insd_binary(), "--config", config, "--duration", "20"}, true);
  ASSERT_TRUE(check->wait_for(30s)) << "insd ran on without its identity";
  std::remove(config.c_str());
  EXPECT_FALSE(check->succeeded());
  EXPECT_TRUE(any_line_has(said(*check), "certificate " + pki().dir + "/nobody_cert.pem does not exist"))
      << "the message must name the missing file";
}

// Cyclone's builtin discovery topics, read by a participant of this process: every participant,
// publication and subscription another process announces on the test domain.
struct Discovery {
  dds_entity_t domain = 0;
  dds_entity_t participant = 0;
  dds_entity_t publications = 0;
  dds_entity_t subscriptions = 0;
  std::map<std::string, dds_guid_t> publisher_of;            // topic -> participant
  std::vector<std::pair<dds_guid_t, std::string>> subscribed;  // (participant, topic)

  Discovery() {
    domain = dds_create_domain(static_cast<dds_domainid_t>(test_domain()), ("file://" + loopback_config()).c_str());
    participant = dds_create_participant(static_cast<dds_domainid_t>(test_domain()), nullptr, nullptr);
    publications = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    subscriptions = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  }
  ~Discovery() { dds_delete(domain); }
  Discovery(const Discovery&) = delete;
  Discovery& operator=(const Discovery&) = delete;

  // Takes every new discovery sample: a read of a fixed batch would return the same first 32
  // samples on every call and never reach the later ones.
  void poll() {
    for (const dds_entity_t reader : {publications, subscriptions}) {
      for (int batch = 0; batch < 64; ++batch) {
        void* samples[32] = {};  // null: Cyclone loans the samples
        dds_sample_info_t infos[32];
        const dds_return_t n = dds_take(reader, samples, infos, 32, 32);
        if (n <= 0) break;
        for (dds_return_t i = 0; i < n; ++i) {
          if (infos[i].valid_data) record(reader, *static_cast<const dds_builtintopic_endpoint_t*>(samples[i]));
        }
        dds_return_loan(reader, samples, n);
      }
    }
  }
  void record(dds_entity_t reader, const dds_builtintopic_endpoint_t& ep) {
    if (reader == publications) {
      publisher_of[ep.topic_name] = ep.participant_key;
    } else {
      subscribed.emplace_back(ep.participant_key, ep.topic_name);
    }
  }
  std::vector<std::string> topics_subscribed_by(const dds_guid_t& who) const {
    std::vector<std::string> out;
    for (const auto& [guid, topic] : subscribed) {
      if (std::memcmp(guid.v, who.v, sizeof guid.v) == 0) out.push_back(topic);
    }
    return out;
  }
};

// Polls discovery until the subscriber `echo` (on insd's nav_state) is seen as a reader of a
// participant other than insd's and has its samples, or 60 s pass (a loaded CI machine); then a
// second more, so every endpoint insd has is announced. Returns whether the subscriber was seen: the positive control
// that readers are discovered at all.
bool wait_until_subscriber_seen(Discovery& discovery, Child& echo, const std::string& nav_topic) {
  const auto end = std::chrono::steady_clock::now() + 60s;
  bool echo_seen = false;
  while (std::chrono::steady_clock::now() < end) {
    discovery.poll();
    echo_seen = std::any_of(discovery.subscribed.begin(), discovery.subscribed.end(), [&](const auto& s) {
      return s.second == nav_topic && discovery.publisher_of.count(nav_topic) != 0 &&
             std::memcmp(s.first.v, discovery.publisher_of[nav_topic].v, sizeof s.first.v) != 0;
    });
    // The subscriber is polled on its own: its exit status is read whether or not it was seen.
    const bool echo_done = echo.poll();
    if (echo_seen && echo_done) break;
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(1s);
  discovery.poll();
  return echo_seen;
}

// Every topic a publisher of `topics` subscribes to (each of insd's sinks may have its own
// participant): empty when insd opened no reader.
std::vector<std::string> topics_read_by_publishers_of(const Discovery& discovery, const std::vector<std::string>& topics) {
  std::vector<std::string> read;
  for (const std::string& t : topics) {
    const auto it = discovery.publisher_of.find(t);
    if (it == discovery.publisher_of.end()) continue;
    for (const std::string& r : discovery.topics_subscribed_by(it->second)) read.push_back(t + " -> " + r);
  }
  return read;
}

TEST(InsdNetworkInput, RunningInsdHasNoReadersWhileItsSubscriberIsSeen) {
  if (!std::filesystem::exists(insd_binary())) GTEST_SKIP() << insd_binary() << " is not built";
  const std::string ns = unique_namespace("noreader");
  const std::string config = write_config("plain", ns, "");
  Discovery discovery;
  auto service = spawn_process({insd_binary(), "--config", config, "--duration", "70"}, true);
  // A subscriber on insd's topics: the positive control that readers are seen at all.
  auto echo = spawn_echo({"--namespace", ns, "--topic", "nav_state", "--count", "3", "--timeout", "60"});
  const std::string nav_topic = "rt/" + ns + "/nav_state";
  const bool echo_seen = wait_until_subscriber_seen(discovery, *echo, nav_topic);
  service->interrupt_and_wait();
  std::remove(config.c_str());
  ASSERT_EQ(discovery.publisher_of.count(nav_topic), 1u) << "insd's publication was never discovered";
  echo->wait_for(5s);
  const auto lines_of = [](const Child& c) {
    std::string all;
    for (const auto& l : said(c)) all += "  " + l + "\n";
    return all;
  };
  EXPECT_TRUE(echo_seen) << "the subscriber's reader was never discovered, so the check below would prove nothing;\n"
                         << "the subscriber said:\n" << lines_of(*echo) << "insd said:\n" << lines_of(*service);
  EXPECT_TRUE(echo->succeeded()) << "the subscriber said:\n" << lines_of(*echo);
  const auto insd_reads = discovery.topics_subscribed_by(discovery.publisher_of[nav_topic]);
  EXPECT_TRUE(insd_reads.empty()) << "insd subscribes to " << insd_reads.size() << " topic(s), the first "
                                  << (insd_reads.empty() ? "" : insd_reads.front());
}

// The flight controller's end of insd's MAVLink link: a UDP socket on the loopback.
struct FlightControllerUdp {
  int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  std::uint16_t port = 0;
  sockaddr_in insd{};  // where insd's frames come from, once one has
  bool heard = false;
  FlightControllerUdp() {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    socklen_t len = sizeof addr;
    getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    port = ntohs(addr.sin_port);
  }
  ~FlightControllerUdp() { close(fd); }
  int receive_all() {  // datagrams waiting; learns insd's address
    int n = 0;
    std::uint8_t buf[512];
    socklen_t len = sizeof insd;
    while (recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&insd), &len) > 0) {
      ++n;
      heard = true;
      len = sizeof insd;
    }
    return n;
  }
  void send_to_insd(std::span<const std::uint8_t> bytes) const {
    sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&insd), sizeof insd);
  }
};

// The receive queue (bytes) of the UDP socket bound to `port` in this network namespace, from
// /proc/net/udp ("local_address tx_queue:rx_queue" in hex); -1 when there is none.
long udp_rx_queue_of_port(std::uint16_t port) {
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string slot, local, remote, state, queues;
    words >> slot >> local >> remote >> state >> queues;
    const auto colon = local.find(':');
    if (colon == std::string::npos || std::stoul(local.substr(colon + 1), nullptr, 16) != port) continue;
    return std::stol(queues.substr(queues.find(':') + 1), nullptr, 16);
  }
  return -1;
}

// The autopilot outputs beside the ROS 2 one: px4_dds (PX4's topics), ardupilot_dds (rt/ap/tf)
// and mavlink (UDP, GPS_INPUT on too) must open no DDS reader either, and insd reads nothing from
// its MAVLink link: a flight controller's HEARTBEATs and anything else it sends stay in insd's
// socket unread, so nothing it sends can change what insd computes. (The autopilot issue allows
// reading HEARTBEATs to know the link is up; insd does not need even that.)
TEST(InsdNetworkInput, AutopilotOutputsOpenNoReaderAndTheMavlinkLinkIsNeverRead) {
  if (!std::filesystem::exists(insd_binary())) GTEST_SKIP() << insd_binary() << " is not built";
  const std::string ns = unique_namespace("apreader");
  FlightControllerUdp fc;
  const std::string config = "/tmp/insd_dds_sec_autopilot_" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream out(config);
    out << service_config_text(ns) << "\n[[sink]]\nplugin = \"px4_dds\"\ndomain = " << test_domain()
        << "\nnamespace = \"" << ns << "\"\ncyclone_config = \"" << loopback_config() << "\"\n"
        << "\n[[sink]]\nplugin = \"ardupilot_dds\"\ndomain = " << test_domain() << "\ncyclone_config = \""
        << loopback_config() << "\"\n"
        << "\n[[sink]]\nplugin = \"mavlink\"\nhost = \"127.0.0.1\"\nport = " << fc.port << "\ngps_input = true\n";
  }
  Discovery discovery;
  auto service = spawn_process({insd_binary(), "--config", config, "--duration", "40"}, true);
  auto echo = spawn_echo({"--namespace", ns, "--topic", "nav_state", "--count", "3", "--timeout", "30"});
  const std::string nav_topic = "rt/" + ns + "/nav_state";
  const bool echo_seen = wait_until_subscriber_seen(discovery, *echo, nav_topic);

  // The flight controller talks back: HEARTBEATs of an ArduPilot quadcopter, a forged ODOMETRY
  // and noise, to the port insd sends from.
  fc.receive_all();
  ASSERT_TRUE(fc.heard) << "insd sent nothing on its MAVLink link";
  insd::mavlink::Payload<insd::mavlink::kHeartbeat> heartbeat;
  heartbeat.put(insd::mavlink::kHeartbeat.offset_of("type"), std::uint8_t{2});       // MAV_TYPE_QUADROTOR
  heartbeat.put(insd::mavlink::kHeartbeat.offset_of("autopilot"), std::uint8_t{3});  // ARDUPILOTMEGA
  heartbeat.put(insd::mavlink::kHeartbeat.offset_of("mavlink_version"), std::uint8_t{3});
  insd::mavlink::Payload<insd::mavlink::kOdometry> forged;
  forged.put(insd::mavlink::kOdometry.offset_of("x"), 1e6f);
  std::array<std::uint8_t, insd::mavlink::kMaxFrameLength> frame{};
  const std::uint8_t noise[] = {0xFD, 0xFF, 0x00, 0x13, 0x37, 0xFE, 0x09};
  for (std::uint8_t seq = 0; seq < 50; ++seq) {
    fc.send_to_insd({frame.data(), insd::mavlink::encode(heartbeat, {1, 1}, seq, frame)});
    fc.send_to_insd({frame.data(), insd::mavlink::encode(forged, {1, 1}, seq, frame)});
    fc.send_to_insd(noise);
  }
  std::this_thread::sleep_for(1500ms);
  const long unread = udp_rx_queue_of_port(ntohs(fc.insd.sin_port));
  const int sent_after = fc.receive_all();
  discovery.poll();
  service->interrupt_and_wait();
  std::remove(config.c_str());

  EXPECT_TRUE(echo_seen) << "the subscriber's reader was never discovered, so the check below would prove nothing";
  std::vector<std::string> insd_topics = {nav_topic, "rt/ap/tf"};
  for (const auto& [topic, who] : discovery.publisher_of)
    if (topic.rfind("rt/" + ns + "/fmu/in/", 0) == 0) insd_topics.push_back(topic);
  ASSERT_EQ(insd_topics.size(), 4u) << "PX4's vehicle_visual_odometry and aux_global_position not both discovered";
  for (const std::string& t : insd_topics)
    EXPECT_EQ(discovery.publisher_of.count(t), 1u) << t << ": insd's publication was never discovered";
  const auto reads = topics_read_by_publishers_of(discovery, insd_topics);
  EXPECT_TRUE(reads.empty()) << "insd subscribes: " << (reads.empty() ? "" : reads.front());
  // Nor through a participant that publishes nothing: on this test's domain the only reader is
  // the subscriber's own on nav_state.
  // (This process's own participant, with its readers of the discovery topics, left aside.)
  dds_guid_t self{};
  ASSERT_EQ(dds_get_guid(discovery.participant, &self), DDS_RETCODE_OK);
  for (const auto& [who, topic] : discovery.subscribed) {
    if (std::memcmp(who.v, self.v, sizeof self.v) != 0) {
      EXPECT_EQ(topic, nav_topic) << "a reader on " << topic;
    }
  }
  EXPECT_GT(unread, 0) << "the flight controller's frames left insd's socket: insd read its MAVLink link";
  EXPECT_GT(sent_after, 0) << "insd stopped sending while the flight controller talked to it";
}

}  // namespace
