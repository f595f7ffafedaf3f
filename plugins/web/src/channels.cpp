#include "insd/web/channels.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>

#include "insd/navmath/rotation.hpp"
#include "insd/web/json_writer.hpp"

namespace insd::web {
namespace {

// Shared schema pieces. Foxglove's well-known schemas (foxglove.LocationFix,
// foxglove.FrameTransform) are written field for field as Foxglove's schema repository defines
// them, so its map and 3-D panels recognise the messages by schema name.
#define INSD_TIME R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})"
#define INSD_XYZ R"({"type":"object","properties":{"x":{"type":["number","null"]},"y":{"type":["number","null"]},"z":{"type":["number","null"]}}})"
#define INSD_NED R"({"type":"object","properties":{"n":{"type":["number","null"]},"e":{"type":["number","null"]},"d":{"type":["number","null"]}}})"
#define INSD_FLAGS R"({"type":"array","items":{"type":"string"}})"

constexpr std::string_view kImuSchema = R"({"title":"insd.Imu","description":"IMU sample, body frame FRD","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"t_ns":{"type":"integer"},"frame_id":{"type":"string"},"source_id":{"type":"integer"},"counter":{"type":"integer"},)"
    R"("angular_velocity_rad_s":)" INSD_XYZ R"(,"linear_acceleration_m_s2":)" INSD_XYZ R"(,"flags":{"type":"integer"}}})";

constexpr std::string_view kMagSchema = R"({"title":"insd.Mag","description":"magnetic flux density, body frame FRD","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"t_ns":{"type":"integer"},"frame_id":{"type":"string"},"source_id":{"type":"integer"},"counter":{"type":"integer"},)"
    R"("magnetic_field_uT":)" INSD_XYZ R"(,"flags":{"type":"integer"}}})";

constexpr std::string_view kLocationFixSchema = R"({"title":"foxglove.LocationFix","description":"A navigation satellite fix for any Global Navigation Satellite System","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"frame_id":{"type":"string"},"latitude":{"type":"number"},"longitude":{"type":"number"},"altitude":{"type":"number"},)"
    R"("position_covariance":{"type":"array","items":{"type":"number"},"minItems":9,"maxItems":9},)"
    R"("position_covariance_type":{"type":"integer","oneOf":[{"title":"UNKNOWN","const":0},{"title":"APPROXIMATED","const":1},{"title":"DIAGONAL_KNOWN","const":2},{"title":"KNOWN","const":3}]}}})";

constexpr std::string_view kGnssStatusSchema = R"({"title":"insd.GnssStatus","description":"the GNSS fix's fields beside its position","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"t_ns":{"type":"integer"},"utc_ns":{"type":"integer"},"source_id":{"type":"integer"},"fix_type":{"type":"integer"},"gga_quality":{"type":"integer"},"satellites":{"type":"integer"},)"
    R"("lat_deg":{"type":["number","null"]},"lon_deg":{"type":["number","null"]},"alt_hae_m":{"type":["number","null"]},"alt_msl_m":{"type":["number","null"]},"speed_m_s":{"type":["number","null"]},"course_deg":{"type":["number","null"]},"vel_down_m_s":{"type":["number","null"]},)"
    R"("hdop":{"type":["number","null"]},"vdop":{"type":["number","null"]},"pdop":{"type":["number","null"]},"flags":{"type":"integer"}}})";

constexpr std::string_view kNavSchema = R"({"title":"insd.NavState","description":"the published estimate: attitude body FRD -> NED (Hamilton, scalar first), Euler ZYX, NED velocity and position from the origin, variances (1-sigma squared) of attitude error about N, E, D, velocity and position","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"t_ns":{"type":"integer"},"utc_ns":{"type":"integer"},)"
    R"("q_nb":{"type":"object","properties":{"w":{"type":"number"},"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},)"
    R"("roll_rad":{"type":"number"},"pitch_rad":{"type":"number"},"yaw_rad":{"type":"number"},"rate_rad_s":)" INSD_XYZ R"(,)"
    R"("v_ned_m_s":)" INSD_NED R"(,"p_ned_m":)" INSD_NED R"(,"lat_deg":{"type":["number","null"]},"lon_deg":{"type":["number","null"]},"alt_m":{"type":["number","null"]},"alt_msl_m":{"type":["number","null"]},)"
    R"("height_above_takeoff_m":{"type":["number","null"]},"height_above_takeoff_var_m2":{"type":["number","null"]},"wind_ned_m_s":)" INSD_NED R"(,)"
    R"("origin":{"type":"object","properties":{"lat_deg":{"type":["number","null"]},"lon_deg":{"type":["number","null"]},"alt_m":{"type":["number","null"]}}},)"
    R"("gyro_bias_rad_s":)" INSD_XYZ R"(,"accel_bias_m_s2":)" INSD_XYZ R"(,"att_var_rad2":)" INSD_NED R"(,"vel_var_m2_s2":)" INSD_NED R"(,"pos_var_m2":)" INSD_NED R"(,)"
    R"("gyro_bias_var":)" INSD_XYZ R"(,"accel_bias_var":)" INSD_XYZ R"(,"test_ratios":{"type":"object","properties":{"accel":{"type":["number","null"]},"mag":{"type":["number","null"]},"gnss_pos":{"type":["number","null"]},"gnss_vel":{"type":["number","null"]}}},)"
    R"("health":{"type":"integer"},"health_flags":)" INSD_FLAGS R"(,"validity":{"type":"integer"},"validity_flags":)" INSD_FLAGS R"(,)"
    R"("estimator":{"type":"string"},"active":{"type":"integer"},"failovers":{"type":"integer"},"failover_reason":{"type":"string"},"reset_counter":{"type":"integer"}}})";

constexpr std::string_view kFrameTransformSchema = R"({"title":"foxglove.FrameTransform","description":"A transform between two reference frames in 3D space","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":)" INSD_XYZ R"(,)"
    R"("rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";

#define INSD_STREAM R"({"type":"object","properties":{"name":{"type":"string"},"records_in":{"type":"integer"},"consumed":{"type":"integer"},"dropped":{"type":"integer"},"malformed":{"type":"integer"},"rejected":{"type":"integer"},"time_rejected":{"type":"integer"},"rate_hz":{"type":"number"},"learned_rate_hz":{"type":"number"},"age_ns":{"type":"integer"},"stalls":{"type":"integer"},"rate_faults":{"type":"integer"},"flags":{"type":"integer"},"flag_names":)" INSD_FLAGS R"(}})"
#define INSD_HIST R"({"type":"array","items":{"type":"integer"},"description":"log2 bins: bin i counts [2^(i+7), 2^(i+8)) ns"})"

constexpr std::string_view kDiagnosticsSchema = R"({"title":"insd.Diagnostics","description":"the deadline monitor and every stream's counters, once a diagnostics period","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"t_ns":{"type":"integer"},"deadline":{"type":"object","properties":{"period_ns":{"type":"integer"},"cycles":{"type":"integer"},"misses":{"type":"integer"},"skipped_periods":{"type":"integer"},"longest_miss_run":{"type":"integer"},)"
    R"("wake_min_ns":{"type":"integer"},"wake_mean_ns":{"type":"integer"},"wake_max_ns":{"type":"integer"},"exec_min_ns":{"type":"integer"},"exec_mean_ns":{"type":"integer"},"exec_max_ns":{"type":"integer"},)"
    R"("wake_hist":)" INSD_HIST R"(,"exec_hist":)" INSD_HIST R"(}},"sources":{"type":"array","items":)" INSD_STREAM R"(},"sinks":{"type":"array","items":)" INSD_STREAM R"(},)"
    R"("realtime_flags":)" INSD_FLAGS R"(,"priority":{"type":"integer"}}})";

constexpr std::string_view kHealthSchema = R"({"title":"insd.Health","description":"which estimator is published, failover state, and both estimators' health flags","type":"object","properties":{)"
    R"("timestamp":)" INSD_TIME R"(,"t_ns":{"type":"integer"},"active":{"type":"string","enum":["primary","fallback"]},"active_estimator":{"type":"string"},"primary":{"type":"string"},"fallback":{"type":"string"},)"
    R"("failovers":{"type":"integer"},"failover_reason":{"type":"string"},"primary_health":{"type":"integer"},"primary_health_flags":)" INSD_FLAGS R"(,)"
    R"("fallback_health":{"type":"integer"},"fallback_health_flags":)" INSD_FLAGS R"(,"primary_faults":{"type":"integer"},"fallback_faults":{"type":"integer"},)"
    R"("nav_health":{"type":"integer"},"nav_health_flags":)" INSD_FLAGS R"(,"validity_flags":)" INSD_FLAGS R"(}})";

const std::array<ChannelInfo, kChannelCount> kChannels{{
    {Channel::kImu, "/imu", "insd.Imu", kImuSchema},
    {Channel::kMag, "/mag", "insd.Mag", kMagSchema},
    {Channel::kGnss, "/gnss", "foxglove.LocationFix", kLocationFixSchema},
    {Channel::kGnssStatus, "/gnss/status", "insd.GnssStatus", kGnssStatusSchema},
    {Channel::kNav, "/nav", "insd.NavState", kNavSchema},
    {Channel::kNavLocation, "/nav/location", "foxglove.LocationFix", kLocationFixSchema},
    {Channel::kTransform, "/tf", "foxglove.FrameTransform", kFrameTransformSchema},
    {Channel::kDiagnostics, "/diagnostics", "insd.Diagnostics", kDiagnosticsSchema},
    {Channel::kHealth, "/health", "insd.Health", kHealthSchema},
}};

struct FlagName {
  std::uint32_t bit;
  std::string_view name;
};
constexpr FlagName kHealthNames[] = {
    {kHealthInitialising, "initialising"},       {kHealthAccelRejected, "accel_rejected"},
    {kHealthAccelDownWeighted, "accel_down_weighted"}, {kHealthMagRejected, "mag_rejected"},
    {kHealthMagDisturbed, "mag_disturbed"},      {kHealthAtRest, "at_rest"},
    {kHealthGnssRejected, "gnss_rejected"},      {kHealthDeadReckoning, "dead_reckoning"},
    {kHealthNumericalFault, "numerical_fault"},  {kHealthCovarianceBound, "covariance_bound"},
    {kHealthNoMag, "no_mag"},
};
constexpr FlagName kValidityNames[] = {
    {kNavAttitudeValid, "attitude"}, {kNavHeadingValid, "heading"}, {kNavVelocityValid, "velocity"},
    {kNavPositionValid, "position"}, {kNavUtcFromGnss, "utc_from_gnss"},
};
constexpr FlagName kStreamNames[] = {
    {kStreamStale, "stale"}, {kStreamFinished, "finished"}, {kStreamFailed, "failed"},
    {kStreamDegraded, "degraded"}, {kStreamUnbalanced, "unbalanced"},
};
constexpr FlagName kRealtimeNames[] = {
    {kRtFifo, "sched_fifo"}, {kRtMemoryLocked, "memory_locked"}, {kRtAffinity, "affinity"},
    {kRtLockstep, "lockstep"},
};

template <std::size_t N>
void flag_names(JsonWriter& w, std::string_view key, std::uint32_t value, const FlagName (&names)[N]) {
  w.key(key).begin_array();
  for (const FlagName& f : names)
    if (value & f.bit) w.string(f.name);
  w.end_array();
}

// Foxglove's time: {sec, nsec}.
void time_object(JsonWriter& w, std::int64_t t_ns) {
  const std::int64_t t = t_ns > 0 ? t_ns : 0;
  w.key("timestamp").begin_object().field_int("sec", t / 1'000'000'000).field_int("nsec", t % 1'000'000'000).end_object();
}

void timestamp(JsonWriter& w, std::int64_t t_ns) {
  time_object(w, t_ns);
  w.field_int("t_ns", t_ns);
}

// `out` started afresh as a message object stamped at t_ns; the caller adds its fields and closes it.
JsonWriter stamped_message(std::string& out, std::int64_t t_ns) {
  out.clear();
  JsonWriter w(out);
  w.begin_object();
  timestamp(w, t_ns);
  return w;
}

// The fields of an IMU or magnetometer sample's origin: the body frame, the source, the counter.
template <class Sample>
void body_sample(JsonWriter& w, const Sample& s) {
  w.field_str("frame_id", "body_frd").field_uint("source_id", s.source_id).field_uint("counter", s.counter);
}

void ned(JsonWriter& w, std::string_view k, const Vec3& v) { w.vec3(k, v.data(), "ned"); }
void xyz(JsonWriter& w, std::string_view k, const Vec3& v) { w.vec3(k, v.data(), "xyz"); }

void location_fix(JsonWriter& w, std::int64_t t_ns, std::string_view frame, double lat, double lon, double alt,
                  const std::array<double, 9>& cov, int cov_type) {
  w.begin_object();
  time_object(w, t_ns);
  w.field_str("frame_id", frame).field("latitude", lat).field("longitude", lon).field("altitude", alt);
  w.key("position_covariance").begin_array();
  for (const double c : cov) w.number(c);
  w.end_array().field_int("position_covariance_type", cov_type).end_object();
}

void stream(JsonWriter& w, const StreamStats& s) {
  w.begin_object().key("name").string_field(s.name, kStreamNameLen);
  w.field_uint("records_in", s.records_in).field_uint("consumed", s.consumed).field_uint("dropped", s.dropped);
  w.field_uint("malformed", s.malformed).field_uint("rejected", s.rejected).field_uint("time_rejected", s.time_rejected);
  w.field("rate_hz", static_cast<double>(s.rate_hz)).field("learned_rate_hz", static_cast<double>(s.learned_rate_hz));
  w.field_int("age_ns", s.age_ns).field_uint("stalls", s.stalls).field_uint("rate_faults", s.rate_faults);
  w.field_uint("flags", s.flags);
  flag_names(w, "flag_names", s.flags, kStreamNames);
  w.end_object();
}

void hist(JsonWriter& w, std::string_view k, const std::uint32_t (&h)[kLatencyBins]) {
  w.key(k).begin_array();
  for (const std::uint32_t c : h) w.uinteger(c);
  w.end_array();
}

}  // namespace

const ChannelInfo& channel_info(Channel c) { return kChannels[static_cast<std::uint32_t>(c) - kFirstChannel]; }

bool is_channel(std::uint64_t id) { return id >= kFirstChannel && id < kFirstChannel + kChannelCount; }

std::string_view failover_reason_key(std::uint8_t reason) {
  switch (static_cast<FailoverReason>(reason)) {
    case FailoverReason::kNone: return "none";
    case FailoverReason::kNonFinite: return "non_finite";
    case FailoverReason::kQuaternionNorm: return "quaternion_norm";
    case FailoverReason::kCovariance: return "covariance";
    case FailoverReason::kInnovations: return "innovations";
    case FailoverReason::kDisagreement: return "disagreement";
    case FailoverReason::kUpdateTime: return "update_time";
    case FailoverReason::kForced: return "forced";
    case FailoverReason::kRecovered: return "recovered";
  }
  return "unknown";
}

std::string advertise_message() {
  std::string out;
  JsonWriter w(out);
  w.begin_object().field_str("op", "advertise").key("channels").begin_array();
  for (const ChannelInfo& c : kChannels) {
    w.begin_object().field_uint("id", static_cast<std::uint32_t>(c.id)).field_str("topic", c.topic);
    w.field_str("encoding", "json").field_str("schemaName", c.schema_name).field_str("schema", c.schema);
    w.field_str("schemaEncoding", "jsonschema").end_object();
  }
  w.end_array().end_object();
  return out;
}

void encode_imu(const ImuSample& s, std::string& out) {
  JsonWriter w = stamped_message(out, s.t_ns);
  body_sample(w, s);
  xyz(w, "angular_velocity_rad_s", s.gyro_rad_s);
  xyz(w, "linear_acceleration_m_s2", s.accel_m_s2);
  w.field_uint("flags", s.flags).end_object();
}

void encode_mag(const MagSample& s, std::string& out) {
  JsonWriter w = stamped_message(out, s.t_ns);
  body_sample(w, s);
  xyz(w, "magnetic_field_uT", s.mag_uT);
  w.field_uint("flags", s.flags).end_object();
}

bool encode_gnss_location(const GnssFix& f, std::string& out) {
  out.clear();
  if (!std::isfinite(f.lat_deg) || !std::isfinite(f.lon_deg)) return false;
  JsonWriter w(out);
  // The receiver reports dilution, not a covariance: Foxglove draws no ellipse (type UNKNOWN).
  location_fix(w, f.t_ns, "gnss", f.lat_deg, f.lon_deg, std::isfinite(f.alt_hae_m) ? f.alt_hae_m : 0.0, {}, 0);
  return true;
}

void encode_gnss_status(const GnssFix& f, std::string& out) {
  JsonWriter w = stamped_message(out, f.t_ns);
  w.field_int("utc_ns", f.utc_ns).field_uint("source_id", f.source_id);
  w.field_uint("fix_type", static_cast<unsigned>(f.fix_type)).field_uint("gga_quality", f.gga_quality);
  w.field_uint("satellites", f.satellites);
  w.field("lat_deg", f.lat_deg).field("lon_deg", f.lon_deg).field("alt_hae_m", f.alt_hae_m).field("alt_msl_m", f.alt_msl_m);
  w.field("speed_m_s", f.speed_m_s).field("course_deg", f.course_deg).field("vel_down_m_s", f.vel_down_m_s);
  w.field("hdop", static_cast<double>(f.hdop)).field("vdop", static_cast<double>(f.vdop)).field("pdop", static_cast<double>(f.pdop));
  w.field_uint("flags", f.flags).end_object();
}

void encode_nav(const NavState& n, std::string& out) {
  JsonWriter w = stamped_message(out, n.t_ns);
  w.field_int("utc_ns", n.utc_ns);
  w.key("q_nb").begin_object().field("w", n.q_nb[0]).field("x", n.q_nb[1]).field("y", n.q_nb[2]).field("z", n.q_nb[3]).end_object();
  w.field("roll_rad", n.euler_rad[0]).field("pitch_rad", n.euler_rad[1]).field("yaw_rad", n.euler_rad[2]);
  xyz(w, "rate_rad_s", n.rate_rad_s);
  ned(w, "v_ned_m_s", n.v_ned_m_s);
  ned(w, "p_ned_m", n.p_ned_m);
  w.field("lat_deg", n.lat_deg).field("lon_deg", n.lon_deg).field("alt_m", n.alt_m).field("alt_msl_m", n.alt_msl_m);
  w.field("height_above_takeoff_m", n.height_above_takeoff_m).field("height_above_takeoff_var_m2", n.height_above_takeoff_var_m2);
  ned(w, "wind_ned_m_s", n.wind_ned_m_s);
  w.key("origin").begin_object().field("lat_deg", n.origin_lat_deg).field("lon_deg", n.origin_lon_deg).field("alt_m", n.origin_alt_m).end_object();
  xyz(w, "gyro_bias_rad_s", n.gyro_bias_rad_s);
  xyz(w, "accel_bias_m_s2", n.accel_bias_m_s2);
  ned(w, "att_var_rad2", n.att_var_rad2);
  ned(w, "vel_var_m2_s2", n.vel_var_m2_s2);
  ned(w, "pos_var_m2", n.pos_var_m2);
  xyz(w, "gyro_bias_var", n.gyro_bias_var);
  xyz(w, "accel_bias_var", n.accel_bias_var);
  w.key("test_ratios").begin_object().field("accel", static_cast<double>(n.accel_test_ratio));
  w.field("mag", static_cast<double>(n.mag_test_ratio)).field("gnss_pos", static_cast<double>(n.gnss_pos_test_ratio));
  w.field("gnss_vel", static_cast<double>(n.gnss_vel_test_ratio)).end_object();
  w.field_uint("health", n.health);
  flag_names(w, "health_flags", n.health, kHealthNames);
  w.field_uint("validity", n.validity);
  flag_names(w, "validity_flags", n.validity, kValidityNames);
  w.key("estimator").string_field(n.estimator, kEstimatorNameLen);
  w.field_uint("active", n.active).field_uint("failovers", n.failovers);
  w.field_str("failover_reason", failover_reason_key(n.failover_reason)).field_uint("reset_counter", n.reset_counter);
  w.end_object();
}

bool encode_nav_location(const NavState& n, std::string& out) {
  out.clear();
  if (!std::isfinite(n.lat_deg) || !std::isfinite(n.lon_deg)) return false;
  JsonWriter w(out);
  // ENU order (east, north, up), as NavSatFix's covariance: the NED diagonal swapped.
  const std::array<double, 9> cov{n.pos_var_m2[1], 0.0, 0.0, 0.0, n.pos_var_m2[0], 0.0, 0.0, 0.0, n.pos_var_m2[2]};
  const bool known = std::isfinite(cov[0]) && std::isfinite(cov[4]) && std::isfinite(cov[8]);
  location_fix(w, n.t_ns, "ins", n.lat_deg, n.lon_deg, std::isfinite(n.alt_m) ? n.alt_m : 0.0,
               known ? cov : std::array<double, 9>{}, known ? 2 : 0);
  return true;
}

bool encode_transform(const NavState& n, std::string& out) {
  out.clear();
  const Eigen::Quaterniond q_nb(n.q_nb[0], n.q_nb[1], n.q_nb[2], n.q_nb[3]);
  if (!std::isfinite(q_nb.w()) || !std::isfinite(q_nb.x()) || !std::isfinite(q_nb.y()) || !std::isfinite(q_nb.z())) return false;
  // world = ENU at the navigation origin, base_link = body FLU (REP-103, what Foxglove's 3-D shows).
  Eigen::Quaterniond q_enu_flu =
      (navmath::enu_attitude_from_ned(q_nb) * Eigen::Quaterniond(navmath::flu_from_frd())).normalized();
  if (q_enu_flu.w() < 0.0) q_enu_flu.coeffs() = -q_enu_flu.coeffs();  // one of the two equal quaternions: w >= 0
  const bool has_p = std::isfinite(n.p_ned_m[0]) && std::isfinite(n.p_ned_m[1]) && std::isfinite(n.p_ned_m[2]);
  const double t[3] = {has_p ? n.p_ned_m[1] : 0.0, has_p ? n.p_ned_m[0] : 0.0, has_p ? -n.p_ned_m[2] : 0.0};
  JsonWriter w(out);
  w.begin_object();
  time_object(w, n.t_ns);
  w.field_str("parent_frame_id", "world").field_str("child_frame_id", "base_link");
  w.vec3("translation", t);
  w.key("rotation").begin_object().field("x", q_enu_flu.x()).field("y", q_enu_flu.y()).field("z", q_enu_flu.z());
  w.field("w", q_enu_flu.w()).end_object().end_object();
  return true;
}

void encode_diagnostics(const Diagnostics& d, std::string& out) {
  JsonWriter w = stamped_message(out, d.t_ns);
  const DeadlineStats& s = d.deadline;
  w.key("deadline").begin_object().field_int("period_ns", s.period_ns).field_uint("cycles", s.cycles);
  w.field_uint("misses", s.misses).field_uint("skipped_periods", s.skipped_periods).field_uint("longest_miss_run", s.longest_miss_run);
  w.field_int("wake_min_ns", s.wake_min_ns).field_int("wake_mean_ns", s.wake_mean_ns).field_int("wake_max_ns", s.wake_max_ns);
  w.field_int("exec_min_ns", s.exec_min_ns).field_int("exec_mean_ns", s.exec_mean_ns).field_int("exec_max_ns", s.exec_max_ns);
  hist(w, "wake_hist", s.wake_hist);
  hist(w, "exec_hist", s.exec_hist);
  w.end_object();
  w.key("sources").begin_array();
  for (int i = 0; i < d.n_sources && i < kMaxStreams; ++i) stream(w, d.sources[i]);
  w.end_array().key("sinks").begin_array();
  for (int i = 0; i < d.n_sinks && i < kMaxStreams; ++i) stream(w, d.sinks[i]);
  w.end_array();
  flag_names(w, "realtime_flags", d.realtime, kRealtimeNames);
  w.field_uint("priority", d.priority).end_object();
}

void encode_health(const Diagnostics& d, const NavState& n, std::string& out) {
  JsonWriter w = stamped_message(out, n.t_ns > d.t_ns ? n.t_ns : d.t_ns);
  w.field_str("active", n.active == 0 ? "primary" : "fallback");
  w.key("active_estimator").string_field(n.estimator, kEstimatorNameLen);
  w.key("primary").string_field(d.primary, kEstimatorNameLen);
  w.key("fallback").string_field(d.fallback, kEstimatorNameLen);
  w.field_uint("failovers", n.failovers).field_str("failover_reason", failover_reason_key(n.failover_reason));
  w.field_uint("primary_health", d.primary_health);
  flag_names(w, "primary_health_flags", d.primary_health, kHealthNames);
  w.field_uint("fallback_health", d.fallback_health);
  flag_names(w, "fallback_health_flags", d.fallback_health, kHealthNames);
  w.field_uint("primary_faults", d.primary_faults).field_uint("fallback_faults", d.fallback_faults);
  w.field_uint("nav_health", n.health);
  flag_names(w, "nav_health_flags", n.health, kHealthNames);
  flag_names(w, "validity_flags", n.validity, kValidityNames);
  w.end_object();
}

}  // namespace insd::web
