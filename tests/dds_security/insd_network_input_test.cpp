// insd itself, as a user runs it: the security switch in its config file, and the promise that the
// network cannot change its behaviour because it subscribes to nothing. Skipped when insd (or the
// sim and complementary plugins) are not built.
#include <algorithm>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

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

  void poll() {
    for (const dds_entity_t reader : {publications, subscriptions}) {
      void* samples[32] = {};
      dds_sample_info_t infos[32];
      const dds_return_t n = dds_read(reader, samples, infos, 32, 32);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        if (reader == publications) {
          publisher_of[ep->topic_name] = ep->participant_key;
        } else {
          subscribed.emplace_back(ep->participant_key, ep->topic_name);
        }
      }
      if (n > 0) dds_return_loan(reader, samples, n);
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

TEST(InsdNetworkInput, RunningInsdHasNoReadersWhileItsSubscriberIsSeen) {
  if (!std::filesystem::exists(insd_binary())) GTEST_SKIP() << insd_binary() << " is not built";
  const std::string ns = unique_namespace("noreader");
  const std::string config = write_config("plain", ns, "");
  Discovery discovery;
  auto service = spawn_process({insd_binary(), "--config", config, "--duration", "40"}, true);
  // A subscriber on insd's topics: the positive control that readers are seen at all.
  auto echo = spawn_echo({"--namespace", ns, "--topic", "nav_state", "--count", "3", "--timeout", "30"});
  const std::string nav_topic = "rt/" + ns + "/nav_state";
  const auto end = std::chrono::steady_clock::now() + 30s;
  bool echo_seen = false;
  while (std::chrono::steady_clock::now() < end) {
    discovery.poll();
    echo_seen = std::any_of(discovery.subscribed.begin(), discovery.subscribed.end(), [&](const auto& s) {
      return s.second == nav_topic && discovery.publisher_of.count(nav_topic) != 0 &&
             std::memcmp(s.first.v, discovery.publisher_of[nav_topic].v, sizeof s.first.v) != 0;
    });
    if (echo_seen && echo->poll()) break;
    std::this_thread::sleep_for(50ms);
  }
  // Let discovery settle a little more: insd has been up for seconds, every endpoint is announced.
  std::this_thread::sleep_for(1s);
  discovery.poll();
  service->interrupt_and_wait();
  std::remove(config.c_str());
  ASSERT_EQ(discovery.publisher_of.count(nav_topic), 1u) << "insd's publication was never discovered";
  EXPECT_TRUE(echo_seen) << "the subscriber's reader was never discovered, so the check below would prove nothing";
  EXPECT_TRUE(echo->succeeded());
  const auto insd_reads = discovery.topics_subscribed_by(discovery.publisher_of[nav_topic]);
  EXPECT_TRUE(insd_reads.empty()) << "insd subscribes to " << insd_reads.size() << " topic(s), the first "
                                  << (insd_reads.empty() ? "" : insd_reads.front());
}

}  // namespace
