#include "printers.hpp"

#include <cstring>

#include "insd/fixed_name.hpp"
#include "insd_msgs.h"
#include "ros2_msgs.h"

namespace insd::echo {
namespace {

using dds::TopicId;

std::int64_t stamp_ns(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + t.nanosec;
}

void header(const std_msgs_msg_dds__Header_& h, Emitter& e) {
  e.begin("header");
  e.begin("stamp");
  e.field("sec", std::int64_t{h.stamp.sec});
  e.field("nanosec", std::uint64_t{h.stamp.nanosec});
  e.end();
  e.field("frame_id", h.frame_id != nullptr ? h.frame_id : "");
  e.end();
}

template <typename V>
void vec3(const char* key, const V& v, Emitter& e) {
  e.begin(key);
  e.field("x", v.x);
  e.field("y", v.y);
  e.field("z", v.z);
  e.end();
}

void quat(const char* key, const geometry_msgs_msg_dds__Quaternion_& q, Emitter& e) {
  e.begin(key);
  e.field("x", q.x);
  e.field("y", q.y);
  e.field("z", q.z);
  e.field("w", q.w);
  e.end();
}

void imu(const sensor_msgs_msg_dds__Imu_& m, Emitter& e) {
  header(m.header, e);
  quat("orientation", m.orientation, e);
  e.array("orientation_covariance", m.orientation_covariance, 9);
  vec3("angular_velocity", m.angular_velocity, e);
  e.array("angular_velocity_covariance", m.angular_velocity_covariance, 9);
  vec3("linear_acceleration", m.linear_acceleration, e);
  e.array("linear_acceleration_covariance", m.linear_acceleration_covariance, 9);
}

void mag(const sensor_msgs_msg_dds__MagneticField_& m, Emitter& e) {
  header(m.header, e);
  vec3("magnetic_field", m.magnetic_field, e);
  e.array("magnetic_field_covariance", m.magnetic_field_covariance, 9);
}

void navsat(const sensor_msgs_msg_dds__NavSatFix_& m, Emitter& e) {
  header(m.header, e);
  e.begin("status");
  e.field("status", std::int64_t{m.status.status});
  e.field("service", std::uint64_t{m.status.service});
  e.end();
  e.field("latitude", m.latitude);
  e.field("longitude", m.longitude);
  e.field("altitude", m.altitude);
  e.array("position_covariance", m.position_covariance, 9);
  e.field("position_covariance_type", std::uint64_t{m.position_covariance_type});
}

void odom(const nav_msgs_msg_dds__Odometry_& m, Emitter& e) {
  header(m.header, e);
  e.field("child_frame_id", m.child_frame_id != nullptr ? m.child_frame_id : "");
  e.begin("pose");
  e.begin("pose");
  vec3("position", m.pose.pose.position, e);
  quat("orientation", m.pose.pose.orientation, e);
  e.end();
  e.array("covariance", m.pose.covariance, 36);
  e.end();
  e.begin("twist");
  e.begin("twist");
  vec3("linear", m.twist.twist.linear, e);
  vec3("angular", m.twist.twist.angular, e);
  e.end();
  e.array("covariance", m.twist.covariance, 36);
  e.end();
}

const char* str(const char* s) { return s != nullptr ? s : ""; }

void diagnostics(const diagnostic_msgs_msg_dds__DiagnosticArray_& m, Emitter& e) {
  header(m.header, e);
  e.begin_list("status");
  for (std::uint32_t i = 0; i < m.status._length; ++i) {
    const auto& s = m.status._buffer[i];
    e.begin_item();
    e.field("level", std::uint64_t{s.level});
    e.field("name", str(s.name));
    e.field("message", str(s.message));
    e.field("hardware_id", str(s.hardware_id));
    e.begin_list("values");
    for (std::uint32_t k = 0; k < s.values._length; ++k) {
      e.begin_item();
      e.field("key", str(s.values._buffer[k].key));
      e.field("value", str(s.values._buffer[k].value));
      e.end();
    }
    e.end_list();
    e.end();
  }
  e.end_list();
}

void stamp(const insd_msg_Stamp& s, Emitter& e) {
  e.begin("stamp");
  e.field("t_mono_ns", std::int64_t{s.t_mono_ns});
  e.field("utc_ns", std::int64_t{s.utc_ns});
  e.field("utc_source", s.utc_source == insd_msg_UTC_GNSS ? "gnss" : s.utc_source == insd_msg_UTC_REALTIME ? "realtime" : "unknown");
  e.end();
}

void nav_state(const insd_msg_NavState& m, Emitter& e) {
  stamp(m.stamp, e);
  e.array("q_nb", m.q_nb, 4);
  e.array("euler_rad", m.euler_rad, 3);
  e.array("rate_rad_s", m.rate_rad_s, 3);
  e.array("v_ned_m_s", m.v_ned_m_s, 3);
  e.array("p_ned_m", m.p_ned_m, 3);
  e.field("lat_deg", m.lat_deg);
  e.field("lon_deg", m.lon_deg);
  e.field("alt_m", m.alt_m);
  e.field("origin_lat_deg", m.origin_lat_deg);
  e.field("origin_lon_deg", m.origin_lon_deg);
  e.field("origin_alt_m", m.origin_alt_m);
  e.array("gyro_bias_rad_s", m.gyro_bias_rad_s, 3);
  e.array("accel_bias_m_s2", m.accel_bias_m_s2, 3);
  e.array("att_var_rad2", m.att_var_rad2, 3);
  e.array("vel_var_m2_s2", m.vel_var_m2_s2, 3);
  e.array("pos_var_m2", m.pos_var_m2, 3);
  e.array("gyro_bias_var", m.gyro_bias_var, 3);
  e.array("accel_bias_var", m.accel_bias_var, 3);
  e.field("accel_test_ratio", double{m.accel_test_ratio});
  e.field("mag_test_ratio", double{m.mag_test_ratio});
  e.field("gnss_pos_test_ratio", double{m.gnss_pos_test_ratio});
  e.field("gnss_vel_test_ratio", double{m.gnss_vel_test_ratio});
  e.field("health", std::uint64_t{m.health});
  e.field("validity", std::uint64_t{m.validity});
  e.field("active", std::uint64_t{m.active});
  e.field("failover_reason", std::uint64_t{m.failover_reason});
  e.field("failovers", std::uint64_t{m.failovers});
  e.field("estimator", insd::name_view(m.estimator));
}

void streams(const char* key, const dds_sequence_insd_msg_StreamStats& seq, Emitter& e) {
  e.begin_list(key);
  for (std::uint32_t i = 0; i < seq._length; ++i) {
    const auto& s = seq._buffer[i];
    e.begin_item();
    e.field("name", insd::name_view(s.name));
    e.field("records_in", std::uint64_t{s.records_in});
    e.field("consumed", std::uint64_t{s.consumed});
    e.field("dropped", std::uint64_t{s.dropped});
    e.field("malformed", std::uint64_t{s.malformed});
    e.field("rate_hz", double{s.rate_hz});
    e.field("age_ns", std::int64_t{s.age_ns});
    e.field("flags", std::uint64_t{s.flags});
    e.end();
  }
  e.end_list();
}

void insd_diagnostics(const insd_msg_Diagnostics& m, Emitter& e) {
  stamp(m.stamp, e);
  const auto& d = m.deadline;
  e.begin("deadline");
  e.field("period_ns", std::int64_t{d.period_ns});
  e.field("cycles", std::uint64_t{d.cycles});
  e.field("misses", std::uint64_t{d.misses});
  e.field("skipped_periods", std::uint64_t{d.skipped_periods});
  e.field("longest_miss_run", std::uint64_t{d.longest_miss_run});
  e.field("wake_min_ns", std::int64_t{d.wake_min_ns});
  e.field("wake_mean_ns", std::int64_t{d.wake_mean_ns});
  e.field("wake_max_ns", std::int64_t{d.wake_max_ns});
  e.field("exec_min_ns", std::int64_t{d.exec_min_ns});
  e.field("exec_mean_ns", std::int64_t{d.exec_mean_ns});
  e.field("exec_max_ns", std::int64_t{d.exec_max_ns});
  e.array("wake_hist", d.wake_hist, 24);
  e.array("exec_hist", d.exec_hist, 24);
  e.end();
  streams("sources", m.sources, e);
  streams("sinks", m.sinks, e);
  e.field("realtime", std::uint64_t{m.realtime});
  e.field("priority", std::uint64_t{m.priority});
  e.field("active", std::uint64_t{m.active});
  e.field("failover_reason", std::uint64_t{m.failover_reason});
  e.field("failovers", std::uint64_t{m.failovers});
  e.field("primary_health", std::uint64_t{m.primary_health});
  e.field("fallback_health", std::uint64_t{m.fallback_health});
  e.field("primary", insd::name_view(m.primary));
  e.field("fallback", insd::name_view(m.fallback));
  e.begin("publisher");
  e.field("written", std::uint64_t{m.publisher.written});
  e.field("write_failures", std::uint64_t{m.publisher.write_failures});
  e.field("unconverted", std::uint64_t{m.publisher.unconverted});
  e.end();
}

}  // namespace

void print_sample(TopicId id, const void* sample, Emitter& e) {
  switch (id) {
    case TopicId::kImu: imu(*static_cast<const sensor_msgs_msg_dds__Imu_*>(sample), e); break;
    case TopicId::kMag: mag(*static_cast<const sensor_msgs_msg_dds__MagneticField_*>(sample), e); break;
    case TopicId::kNavSat: navsat(*static_cast<const sensor_msgs_msg_dds__NavSatFix_*>(sample), e); break;
    case TopicId::kOdom: odom(*static_cast<const nav_msgs_msg_dds__Odometry_*>(sample), e); break;
    case TopicId::kDiagnostics:
      diagnostics(*static_cast<const diagnostic_msgs_msg_dds__DiagnosticArray_*>(sample), e);
      break;
    case TopicId::kNavState: nav_state(*static_cast<const insd_msg_NavState*>(sample), e); break;
    case TopicId::kInsdDiagnostics: insd_diagnostics(*static_cast<const insd_msg_Diagnostics*>(sample), e); break;
  }
}

std::int64_t sample_stamp_ns(TopicId id, const void* sample) {
  switch (id) {
    case TopicId::kImu: return stamp_ns(static_cast<const sensor_msgs_msg_dds__Imu_*>(sample)->header.stamp);
    case TopicId::kMag: return stamp_ns(static_cast<const sensor_msgs_msg_dds__MagneticField_*>(sample)->header.stamp);
    case TopicId::kNavSat: return stamp_ns(static_cast<const sensor_msgs_msg_dds__NavSatFix_*>(sample)->header.stamp);
    case TopicId::kOdom: return stamp_ns(static_cast<const nav_msgs_msg_dds__Odometry_*>(sample)->header.stamp);
    case TopicId::kDiagnostics:
      return stamp_ns(static_cast<const diagnostic_msgs_msg_dds__DiagnosticArray_*>(sample)->header.stamp);
    case TopicId::kNavState: return static_cast<const insd_msg_NavState*>(sample)->stamp.utc_ns;
    case TopicId::kInsdDiagnostics: return static_cast<const insd_msg_Diagnostics*>(sample)->stamp.utc_ns;
  }
  return 0;
}

}  // namespace insd::echo
