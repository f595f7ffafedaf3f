// DDS Security on loopback: the secure dds sink in this process (or insd itself), the other
// identities of the test PKI in processes of their own. What is asserted is what an attacker on
// the vehicle network would try: listen without an identity or with one from another CA, listen or
// publish with a real identity that has no permission, publish with permissions it signed itself.
#include <csignal>
#include <fstream>
#include <sys/stat.h>

#include "security_support.hpp"

namespace {

using namespace insd::dds::test;
using namespace std::chrono_literals;
using insd::dds::TopicId;

// Lines of insd-echo --json output that carry a nav_state sample.
std::vector<std::string> nav_lines(const Child& echo) {
  std::vector<std::string> out;
  for (const auto& l : echo.lines()) {
    if (json_topic(l) == "rt/" + pki().ns + "/nav_state") out.push_back(l);
  }
  return out;
}

// Publishes until every child has exited; returns the most readers nav_state's writer was matched
// with at any moment meanwhile.
std::uint32_t publish_counting_matches(insd::dds::DdsSink& sink, std::vector<Child*> children,
                                       std::chrono::milliseconds limit) {
  std::uint32_t most = 0;
  publish_until(
      sink,
      [&] {
        most = std::max(most, sink.matched_subscriptions(TopicId::kNavState));
        return std::all_of(children.begin(), children.end(), [](Child* c) { return c->poll(); });
      },
      limit);
  return most;
}

TEST(DdsSecurity, AuthorisedSubscriberReceivesNavStateFromSecureSink) {
  INSD_REQUIRE_PKI();
  auto sink = started_sink(secure_sink_options());
  ASSERT_TRUE(sink->settings().security.has_value());
  auto echo = spawn_secure_echo(pki().dir, "subscriber", {"--count", "5", "--timeout", "30"});
  publish_until_done(*sink, {echo.get()}, 35s);
  ASSERT_TRUE(echo->wait_for(5s));
  ASSERT_TRUE(echo->succeeded()) << "the authorised subscriber did not receive 5 nav_state samples";
  const auto lines = nav_lines(*echo);
  ASSERT_GE(lines.size(), 5u);
  // The values the sink was given (nav_record), decrypted intact.
  EXPECT_NE(lines.back().find("\"p_ned_m\":[10, 20, -3]"), std::string::npos) << lines.back();
  EXPECT_NE(lines.back().find("\"estimator\":\"ekf\""), std::string::npos) << lines.back();
  EXPECT_EQ(sink->counts().write_failures, 0u);
}

TEST(DdsSecurity, ParticipantsWithoutAValidIdentityReceiveNothing) {
  INSD_REQUIRE_PKI();
  auto sink = started_sink(secure_sink_options());
  // Listening all along: no security at all, and a self-consistent identity from another CA.
  auto plain = spawn_secure_echo("", "", {"--timeout", "60"});
  auto intruder = spawn_secure_echo(pki().dir + "/other-ca", "intruder", {"--timeout", "60"});
  auto authorised = spawn_secure_echo(pki().dir, "subscriber", {"--count", "10", "--timeout", "30"});
  const std::uint32_t matched = publish_counting_matches(*sink, {authorised.get()}, 35s);
  ASSERT_TRUE(authorised->succeeded()) << "the authorised subscriber did not receive 10 samples";
  // While data flowed, the writer matched the authorised reader only.
  EXPECT_EQ(matched, 1u);
  publish_until(*sink, [] { return false; }, 1s);  // a second more for stragglers
  plain->interrupt_and_wait();
  intruder->interrupt_and_wait();
  EXPECT_TRUE(plain->exited && intruder->exited);
  EXPECT_TRUE(nav_lines(*plain).empty()) << "a participant without security received nav_state";
  EXPECT_TRUE(nav_lines(*intruder).empty()) << "an identity from another CA received nav_state";
  // The refusal is visible on the intruder's side: its handshake with insd's identity fails.
  EXPECT_TRUE(any_line_has(intruder->error_lines(), "handshake")) << "no handshake failure logged by the intruder";
}

TEST(DdsSecurity, IdentityWithoutPermissionCanNeitherSubscribeNorPublish) {
  INSD_REQUIRE_PKI();
  auto sink = started_sink(secure_sink_options());
  auto echo = spawn_secure_echo(pki().dir, "denied", {"--count", "1", "--timeout", "10"});
  auto peer = spawn_peer(pki().dir, "denied", 0.5);
  const std::uint32_t matched = publish_counting_matches(*sink, {echo.get(), peer.get()}, 20s);
  ASSERT_TRUE(echo->exited && peer->exited);
  // insd-echo refuses with a usage-level error (2) naming the reason, and prints no sample.
  EXPECT_TRUE(WIFEXITED(echo->status) && WEXITSTATUS(echo->status) == 2);
  EXPECT_TRUE(nav_lines(*echo).empty());
  EXPECT_TRUE(any_line_has(echo->error_lines(), "cannot subscribe to rt/" + pki().ns + "/nav_state: Not Allowed By Security"));
  // The participant itself is allowed in (a valid identity), but neither endpoint is created.
  const auto peer_lines = peer->lines();
  EXPECT_TRUE(any_line_has(peer_lines, "{\"participant\":\"ok\"}"));
  EXPECT_TRUE(any_line_has(peer_lines, "{\"reader\":\"Not Allowed By Security\"}"));
  EXPECT_TRUE(any_line_has(peer_lines, "{\"writer\":\"Not Allowed By Security\"}"));
  EXPECT_EQ(matched, 0u);
}

TEST(DdsSecurity, SamplesFromForgedOrForeignIdentitiesReachNoSubscriber) {
  INSD_REQUIRE_PKI();
  const CycloneLog log;
  auto sink = started_sink(secure_sink_options());
  const std::string other = pki().dir + "/other-ca";
  // Each publishes forged nav_state ("forged") for the whole test: a real identity whose
  // permissions it signed itself (granting everything), an identity from another CA, no security.
  auto forger = spawn_peer(pki().dir, "forger", 6.0,
                           {"--permissions-ca", other + "/permissions_ca.pem", "--governance", other + "/governance.p7s"});
  auto intruder = spawn_peer(other, "intruder", 6.0);
  auto plain = spawn_peer("", "", 6.0);
  auto authorised = spawn_secure_echo(pki().dir, "subscriber", {"--duration", "5"});
  const std::uint32_t matched =
      publish_counting_matches(*sink, {authorised.get(), forger.get(), intruder.get(), plain.get()}, 20s);
  EXPECT_EQ(matched, 1u) << "insd's writer matched a reader other than the authorised one";
  ASSERT_TRUE(authorised->succeeded() && forger->succeeded() && intruder->succeeded() && plain->succeeded());

  const auto lines = nav_lines(*authorised);
  EXPECT_GE(lines.size(), 50u) << "the authorised subscriber should get insd's own 100 Hz nav_state";
  for (const auto& l : lines) {
    ASSERT_EQ(l.find("\"estimator\":\"forged\""), std::string::npos) << "a forged sample was delivered: " << l;
  }
  // Every forger could write locally (its own permissions let it), and no reader ever matched it.
  for (Child* c : {forger.get(), intruder.get(), plain.get()}) {
    const auto out = c->lines();
    EXPECT_TRUE(any_line_has(out, "{\"writer\":\"ok\"}"));
    EXPECT_TRUE(any_line_has(out, "\"matched_readers\":0}")) << (out.empty() ? "" : out.back());
  }
  // insd's side of the refusal of the self-signed permissions, in its own Cyclone log.
  EXPECT_TRUE(any_line_has(log.lines(), "Could not get remote participant"))
      << "insd logged no refusal of the forged permissions";
}

// The config switch, as a user meets it: a missing or unprotected file is named at configure.
TEST(DdsSecurityConfig, MissingPermissionsFileIsAConfigErrorNamingIt) {
  INSD_REQUIRE_PKI();
  toml::table options = secure_sink_options();
  options["security"].as_table()->insert_or_assign("permissions", "no_such_permissions.p7s");
  insd::dds::DdsSink sink;
  const insd::Status st = sink.configure({options, "sink[0] dds", "", {}});
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("permissions " + pki().dir + "/no_such_permissions.p7s does not exist"),
            std::string::npos)
      << st.message();
}

TEST(DdsSecurityConfig, PrivateKeyReadableByOthersIsRefused) {
  INSD_REQUIRE_PKI();
  const std::string key = pki().dir + "/exposed_key.pem";
  std::filesystem::copy_file(pki().dir + "/insd_key.pem", key, std::filesystem::copy_options::overwrite_existing);
  chmod(key.c_str(), 0644);
  toml::table options = secure_sink_options();
  options["security"].as_table()->insert_or_assign("private_key", "exposed_key.pem");
  insd::dds::DdsSink sink;
  const insd::Status st = sink.configure({options, "sink[0] dds", "", {}});
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("private_key " + key + " is readable by every user"), std::string::npos) << st.message();
}

TEST(DdsSecurityConfig, PluginDirWithoutTheSecurityPluginsIsAConfigError) {
  INSD_REQUIRE_PKI();
  toml::table options = secure_sink_options();
  options["security"].as_table()->insert_or_assign("plugin_dir", pki().dir);  // holds certificates only
  insd::dds::DdsSink sink;
  const insd::Status st = sink.configure({options, "sink[0] dds", "", {}});
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("plugin_dir " + pki().dir + " does not hold libdds_security_auth.so"), std::string::npos)
      << st.message();
}

TEST(DdsSecurityConfig, DisabledTableMeansNoSecurity) {
  INSD_REQUIRE_PKI();
  toml::table options = secure_sink_options();
  options["security"].as_table()->insert_or_assign("enabled", false);
  insd::dds::DdsSink sink;
  ASSERT_TRUE(sink.configure({options, "sink[0] dds", "", {}}));
  EXPECT_FALSE(sink.settings().security.has_value());
}

}  // namespace
