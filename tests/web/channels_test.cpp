// The web sink's channel table and encoders, without a server: what Foxglove is told (advertise)
// and what it receives (the JSON of each record) for known inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "insd/web/channels.hpp"
#include "insd/web/json_writer.hpp"

namespace {

using nlohmann::json;
using namespace insd;
using namespace insd::web;

TEST(WebChannels, AdvertiseListsEveryChannelWithAJsonSchema) {
  const json a = json::parse(advertise_message());
  EXPECT_EQ(a["op"], "advertise");
  ASSERT_EQ(a["channels"].size(), kChannelCount);
  std::set<std::string> topics;
  for (const json& c : a["channels"]) {
    EXPECT_TRUE(is_channel(c["id"].get<std::uint64_t>()));
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    const json schema = json::parse(c["schema"].get<std::string>());  // throws if not JSON
    EXPECT_EQ(schema["title"], c["schemaName"]) << c["topic"];
    EXPECT_EQ(schema["type"], "object");
    topics.insert(c["topic"].get<std::string>());
  }
  EXPECT_EQ(topics.size(), kChannelCount);
  EXPECT_FALSE(is_channel(0));
  EXPECT_FALSE(is_channel(kFirstChannel + kChannelCount));
}

TEST(WebChannels, NavValuesRoundTripAndUnknownIsNull) {
  NavState n;
  n.t_ns = 12'345'678'901;
  n.p_ned_m = {1.0 / 3.0, -2.5e-7, 1e300};
  n.v_ned_m_s = kNaN3;
  n.euler_rad = {0.1, -0.2, 3.0};
  n.health = kHealthAtRest | kHealthNoMag;
  std::snprintf(n.estimator, sizeof n.estimator, "e\"k\\f");
  std::string out;
  encode_nav(n, out);
  const json j = json::parse(out);
  EXPECT_EQ(j["t_ns"], n.t_ns);
  EXPECT_EQ(j["timestamp"]["sec"], 12);
  EXPECT_EQ(j["timestamp"]["nsec"], 345'678'901);
  EXPECT_EQ(j["p_ned_m"]["n"].get<double>(), n.p_ned_m[0]);  // shortest round-trip: the same double
  EXPECT_EQ(j["p_ned_m"]["e"].get<double>(), n.p_ned_m[1]);
  EXPECT_EQ(j["p_ned_m"]["d"].get<double>(), n.p_ned_m[2]);
  EXPECT_TRUE(j["v_ned_m_s"]["n"].is_null());
  EXPECT_EQ(j["estimator"], "e\"k\\f");
  EXPECT_EQ(j["health_flags"], json({"at_rest", "no_mag"}));
}

TEST(WebChannels, TransformIsEnuFromFlu) {
  NavState n;
  n.q_nb = {1.0, 0.0, 0.0, 0.0};  // body FRD aligned with NED: facing north, level
  n.p_ned_m = {10.0, 20.0, -3.0};
  std::string out;
  ASSERT_TRUE(encode_transform(n, out));
  const json j = json::parse(out);
  // Facing north in ENU is a +90 deg yaw of FLU from ENU's x (east).
  EXPECT_NEAR(j["rotation"]["w"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(j["rotation"]["z"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(j["rotation"]["x"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["rotation"]["y"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["translation"]["x"], 20.0);  // east
  EXPECT_EQ(j["translation"]["y"], 10.0);  // north
  EXPECT_EQ(j["translation"]["z"], 3.0);   // up
  n.q_nb = {kNaN, 0.0, 0.0, 0.0};
  EXPECT_FALSE(encode_transform(n, out));
}

TEST(WebChannels, LocationFixCarriesTheInsCovarianceInEnuOrder) {
  NavState n;
  n.lat_deg = -0.21;
  n.lon_deg = -78.49;
  n.alt_m = 2850.0;
  n.pos_var_m2 = {4.0, 9.0, 16.0};  // N, E, D
  std::string out;
  ASSERT_TRUE(encode_nav_location(n, out));
  const json j = json::parse(out);
  EXPECT_EQ(j["position_covariance_type"], 2);
  EXPECT_EQ(j["position_covariance"][0], 9.0);   // east
  EXPECT_EQ(j["position_covariance"][4], 4.0);   // north
  EXPECT_EQ(j["position_covariance"][8], 16.0);  // up
  n.pos_var_m2 = kNaN3;
  ASSERT_TRUE(encode_nav_location(n, out));
  EXPECT_EQ(json::parse(out)["position_covariance_type"], 0);
  n.lat_deg = kNaN;  // no position yet: no message (LocationFix has no unknown latitude)
  EXPECT_FALSE(encode_nav_location(n, out));
}

TEST(WebChannels, DiagnosticsAndHealthNameTheirFlags) {
  Diagnostics d;
  d.n_sources = 1;
  std::snprintf(d.sources[0].name, sizeof d.sources[0].name, "sim");
  d.sources[0].flags = kStreamStale;
  d.deadline.wake_hist[3] = 7;
  d.realtime = kRtLockstep;
  std::snprintf(d.primary, sizeof d.primary, "ekf");
  std::string out;
  encode_diagnostics(d, out);
  json j = json::parse(out);
  EXPECT_EQ(j["sources"][0]["name"], "sim");
  EXPECT_EQ(j["sources"][0]["flag_names"], json({"stale"}));
  EXPECT_EQ(j["deadline"]["wake_hist"].size(), static_cast<std::size_t>(kLatencyBins));
  EXPECT_EQ(j["deadline"]["wake_hist"][3], 7);
  EXPECT_EQ(j["realtime_flags"], json({"lockstep"}));
  NavState n;
  n.active = 1;
  n.failover_reason = static_cast<std::uint8_t>(FailoverReason::kDisagreement);
  encode_health(d, n, out);
  j = json::parse(out);
  EXPECT_EQ(j["active"], "fallback");
  EXPECT_EQ(j["failover_reason"], "disagreement");
  EXPECT_EQ(j["primary"], "ekf");
}

}  // namespace
