// The Foxglove channels the web sink publishes: topic, schema name, JSON schema, and the encoder
// turning an insd record into that channel's JSON message.
//
// Frames: /imu, /mag and /nav carry insd's own frames (body FRD, navigation NED, as records.hpp);
// /tf is Foxglove's 3-D convention (world ENU at the navigation origin, body FLU), converted in
// one place (navmath::enu_attitude_from_ned). Times: `timestamp` is the record's t_ns (insd's
// monotonic or data clock) as {sec, nsec}; each message's binary frame carries the same t_ns.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "insd/records.hpp"

namespace insd::web {

enum class Channel : std::uint32_t {
  kImu = 1,
  kMag,
  kGnss,          // foxglove.LocationFix of each GNSS fix (Foxglove's map)
  kGnssStatus,    // the fix's other fields (speed, course, fix type, satellites, DOPs)
  kNav,           // insd.NavState: attitude, velocity, position, biases, variances, health
  kNavLocation,   // foxglove.LocationFix of the INS position, with its covariance
  kTransform,     // foxglove.FrameTransform world (ENU) -> base_link (FLU)
  kDiagnostics,   // insd.Diagnostics: deadline monitor, histograms, per-stream counters
  kHealth,        // insd.Health: active estimator, failover, health flags by name
};
inline constexpr std::uint32_t kFirstChannel = 1;
inline constexpr std::uint32_t kChannelCount = 9;

struct ChannelInfo {
  Channel id;
  std::string_view topic;
  std::string_view schema_name;
  std::string_view schema;  // JSON schema (schemaEncoding "jsonschema")
};

// The channel table, index = id - kFirstChannel.
const ChannelInfo& channel_info(Channel c);
bool is_channel(std::uint64_t id);

// The advertise message listing every channel (sent once to each new client).
std::string advertise_message();

// Message payloads (JSON). Each clears `out` first.
void encode_imu(const ImuSample& s, std::string& out);
void encode_mag(const MagSample& s, std::string& out);
// The two LocationFix encoders write nothing and return false without a position (Foxglove's
// schema has no unknown latitude).
bool encode_gnss_location(const GnssFix& f, std::string& out);
void encode_gnss_status(const GnssFix& f, std::string& out);
void encode_nav(const NavState& n, std::string& out);
bool encode_nav_location(const NavState& n, std::string& out);
// False (nothing written) while the estimate has no position or attitude to show.
bool encode_transform(const NavState& n, std::string& out);
void encode_diagnostics(const Diagnostics& d, std::string& out);
// Health: the Diagnostics' view of both estimators, updated with the newest NavState's.
void encode_health(const Diagnostics& d, const NavState& n, std::string& out);

// Names of the set bits of a HealthFlags / NavValidity / StreamFlags / RealtimeFlags value.
std::string_view failover_reason_key(std::uint8_t reason);

}  // namespace insd::web
