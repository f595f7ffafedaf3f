#include "insd/dds/ros_messages.hpp"

#include <cmath>
#include <cstring>

#include "insd/dds/ros_frames.hpp"
#include "insd/fixed_name.hpp"
#include "insd/local_position.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::dds {
namespace {

char* c_str(const std::string& s) { return const_cast<char*>(s.c_str()); }  // dds_write only reads

bool finite3(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
bool finite4(const Quat& q) { return std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) && std::isfinite(q[3]); }

template <typename Ros>
void put_vector(const Eigen::Vector3d& v, Ros& out) {
  out.x = v.x();
  out.y = v.y();
  out.z = v.z();
}

void put_quat(const Eigen::Quaterniond& q, geometry_msgs_msg_dds__Quaternion_& out) {
  out.x = q.x();
  out.y = q.y();
  out.z = q.z();
  out.w = q.w();
}

// 3x3 block of a row-major n x n array at (row0, col0).
void put_block(const Eigen::Matrix3d& m, double* array, int n, int row0, int col0) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) array[(row0 + r) * n + col0 + c] = m(r, c);
  }
}

// Diagonal variances with NaN (not known) replaced by `unknown`.
Eigen::Matrix3d diag_or(const Vec3& var, double unknown) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) m(i, i) = std::isfinite(var[static_cast<std::size_t>(i)]) ? var[static_cast<std::size_t>(i)] : unknown;
  return m;
}

void fill_header(const Utc& stamp, const std::string& frame_id, std_msgs_msg_dds__Header_& h) {
  fill_time(stamp, h.stamp);
  h.frame_id = c_str(frame_id);
}

}  // namespace

void fill_time(const Utc& utc, builtin_interfaces_msg_dds__Time_& out) {
  // Floor division, so times before the epoch keep nanosec in [0, 1e9) as ROS requires.
  std::int64_t sec = utc.utc_ns / 1'000'000'000;
  std::int64_t nsec = utc.utc_ns % 1'000'000'000;
  if (nsec < 0) {
    nsec += 1'000'000'000;
    sec -= 1;
  }
  out.sec = static_cast<std::int32_t>(sec);
  out.nanosec = static_cast<std::uint32_t>(nsec);
}

bool fill_imu(const ImuSample& s, const NavState* latest, const Utc& stamp, const std::string& frame_id,
              sensor_msgs_msg_dds__Imu_& out) {
  out = {};
  fill_header(stamp, frame_id, out.header);
  const bool gyro_ok = (s.flags & kImuGyroValid) != 0 && finite3(s.gyro_rad_s);
  const bool accel_ok = (s.flags & kImuAccelValid) != 0 && finite3(s.accel_m_s2);
  if (!gyro_ok && !accel_ok) return false;
  if (gyro_ok) {
    put_vector(flu_from_frd(s.gyro_rad_s), out.angular_velocity);
  } else {
    out.angular_velocity_covariance[0] = -1.0;
  }
  if (accel_ok) {
    // Specific force, as ROS wants it: +9.8 m/s^2 on FLU z at rest.
    put_vector(flu_from_frd(s.accel_m_s2), out.linear_acceleration);
  } else {
    out.linear_acceleration_covariance[0] = -1.0;
  }
  if (latest != nullptr && (latest->validity & kNavAttitudeValid) != 0 && finite4(latest->q_nb)) {
    put_quat(enu_flu_attitude(latest->q_nb), out.orientation);
    put_block(enu_cov_from_ned(diag_or(latest->att_var_rad2, 0.0)), out.orientation_covariance, 3, 0, 0);
  } else {
    out.orientation.w = 1.0;
    out.orientation_covariance[0] = -1.0;
  }
  return true;
}

bool fill_mag(const MagSample& s, const Utc& stamp, const std::string& frame_id,
              sensor_msgs_msg_dds__MagneticField_& out) {
  out = {};
  if ((s.flags & kMagValid) == 0 || !finite3(s.mag_uT)) return false;
  fill_header(stamp, frame_id, out.header);
  put_vector(flu_from_frd(s.mag_uT) * 1e-6, out.magnetic_field);  // uT -> T
  return true;
}

bool fill_navsat(const GnssFix& fix, const Utc& stamp, const std::string& frame_id, double uere_m,
                 sensor_msgs_msg_dds__NavSatFix_& out) {
  out = {};
  fill_header(stamp, frame_id, out.header);
  out.status.service = 1;  // GPS: NMEA talkers do not say more in GGA/RMC
  const bool has_fix = fix.fix_type != FixType::kNone && std::isfinite(fix.lat_deg) && std::isfinite(fix.lon_deg);
  if (!has_fix) {
    out.status.status = -1;  // STATUS_NO_FIX
  } else if (fix.gga_quality == 4 || fix.gga_quality == 5) {
    out.status.status = 2;   // STATUS_GBAS_FIX: RTK
  } else if ((fix.flags & kGnssDifferential) != 0 || fix.gga_quality == 2) {
    out.status.status = 1;   // STATUS_SBAS_FIX
  } else {
    out.status.status = 0;   // STATUS_FIX
  }
  out.latitude = fix.lat_deg;
  out.longitude = fix.lon_deg;
  out.altitude = fix.alt_hae_m;  // NaN when the receiver gives no geoid separation, as ROS allows
  if (has_fix && std::isfinite(fix.hdop) && fix.hdop > 0.0f) {
    const double sigma_h = static_cast<double>(fix.hdop) * uere_m;
    // Without VDOP the vertical is taken as twice the horizontal, the usual GPS ratio.
    const double sigma_v = std::isfinite(fix.vdop) && fix.vdop > 0.0f ? static_cast<double>(fix.vdop) * uere_m
                                                                     : 2.0 * sigma_h;
    out.position_covariance[0] = sigma_h * sigma_h;
    out.position_covariance[4] = sigma_h * sigma_h;
    out.position_covariance[8] = sigma_v * sigma_v;
    out.position_covariance_type = 1;  // COVARIANCE_TYPE_APPROXIMATED
  }
  return true;
}

bool fill_odom(const NavState& nav, const Utc& stamp, const std::string& world_frame_id,
               const std::string& body_frame_id, nav_msgs_msg_dds__Odometry_& out) {
  out = {};
  if (!finite4(nav.q_nb)) return false;
  fill_header(stamp, world_frame_id, out.header);
  out.child_frame_id = c_str(body_frame_id);

  double* pose_cov = out.pose.covariance;
  put_quat(enu_flu_attitude(nav.q_nb), out.pose.pose.orientation);
  put_block(enu_cov_from_ned(diag_or(nav.att_var_rad2, kUnknownVariance)), pose_cov, 6, 3, 3);
  // The continuous local position: odom_ned_m when finite, else p_ned_m (insd/local_position.hpp).
  if (const LocalPosition local = local_position(nav); local.valid) {
    put_vector(enu_from_ned(local.p_ned_m), out.pose.pose.position);
    put_block(enu_cov_from_ned(diag_or(local.var_m2, kUnknownVariance)), pose_cov, 6, 0, 0);
  } else {
    put_block(Eigen::Matrix3d::Identity() * kUnknownVariance, pose_cov, 6, 0, 0);
  }

  // ROS odometry twist is in the child (body) frame: rotate NED velocity into the body first.
  double* twist_cov = out.twist.covariance;
  const Eigen::Matrix3d r_bn = navmath::to_eigen(nav.q_nb).normalized().toRotationMatrix().transpose();
  if ((nav.validity & kNavVelocityValid) != 0 && finite3(nav.v_ned_m_s)) {
    const Eigen::Vector3d v_frd = r_bn * navmath::to_eigen(nav.v_ned_m_s);
    put_vector(flu_from_frd(navmath::to_array(v_frd)), out.twist.twist.linear);
    const Eigen::Matrix3d c_frd = r_bn * diag_or(nav.vel_var_m2_s2, kUnknownVariance) * r_bn.transpose();
    put_block(flu_cov_from_frd(c_frd), twist_cov, 6, 0, 0);
  } else {
    put_block(Eigen::Matrix3d::Identity() * kUnknownVariance, twist_cov, 6, 0, 0);
  }
  if (finite3(nav.rate_rad_s)) {
    put_vector(flu_from_frd(nav.rate_rad_s), out.twist.twist.angular);
    // The rate is bias-corrected: its error is the bias estimate's error.
    put_block(flu_cov_from_frd(diag_or(nav.gyro_bias_var, 0.0)), twist_cov, 6, 3, 3);
  } else {
    put_block(Eigen::Matrix3d::Identity() * kUnknownVariance, twist_cov, 6, 3, 3);
  }
  return true;
}

namespace {

DiagStatus stream_status(const char* kind, const StreamStats& s) {
  DiagStatus st;
  st.name = std::string("insd: ") + kind + " " + std::string(name_view(s.name));
  if ((s.flags & kStreamFailed) != 0) {
    st.level = DiagLevel::kError;
    st.message = "failed";
  } else if ((s.flags & kStreamStale) != 0) {
    st.level = DiagLevel::kStale;
    st.message = "no data";
  } else if ((s.flags & kStreamDegraded) != 0 || s.dropped > 0) {
    st.level = DiagLevel::kWarn;
    st.message = (s.flags & kStreamDegraded) != 0 ? "degraded" : "dropping records";
  } else if ((s.flags & kStreamFinished) != 0) {
    st.message = "finished";
  } else {
    st.message = "ok";
  }
  st.values = {{"records_in", std::to_string(s.records_in)},
               {"consumed", std::to_string(s.consumed)},
               {"dropped", std::to_string(s.dropped)},
               {"malformed", std::to_string(s.malformed)},
               {"rate_hz", std::to_string(s.rate_hz)},
               {"age_ns", std::to_string(s.age_ns)},
               {"flags", std::to_string(s.flags)}};
  return st;
}

}  // namespace

std::vector<DiagStatus> diagnostic_statuses(const Diagnostics& d, const PublisherCounts& pub) {
  std::vector<DiagStatus> out;

  DiagStatus est;
  est.name = "insd: estimator";
  const std::uint32_t health = d.active == 0 ? d.primary_health : d.fallback_health;
  if ((health & kHealthNumericalFault) != 0) {
    est.level = DiagLevel::kError;
    est.message = "numerical fault";
  } else if (d.active != 0) {
    est.level = DiagLevel::kWarn;
    est.message = "running on the fallback estimator";
  } else if ((health & kHealthInitialising) != 0) {
    est.level = DiagLevel::kWarn;
    est.message = "initialising";
  } else {
    est.message = "ok";
  }
  est.values = {{"primary", std::string(name_view(d.primary))},
                {"fallback", std::string(name_view(d.fallback))},
                {"active", d.active == 0 ? "primary" : "fallback"},
                {"failovers", std::to_string(d.failovers)},
                {"failover_reason", std::to_string(d.failover_reason)},
                {"primary_health", std::to_string(d.primary_health)},
                {"fallback_health", std::to_string(d.fallback_health)}};
  out.push_back(std::move(est));

  DiagStatus dl;
  dl.name = "insd: deadline";
  dl.level = d.deadline.misses > 0 ? DiagLevel::kWarn : DiagLevel::kOk;
  dl.message = (d.realtime & kRtFifo) != 0 ? "SCHED_FIFO" : "normal scheduling";
  dl.values = {{"period_ns", std::to_string(d.deadline.period_ns)},
               {"cycles", std::to_string(d.deadline.cycles)},
               {"misses", std::to_string(d.deadline.misses)},
               {"skipped_periods", std::to_string(d.deadline.skipped_periods)},
               {"wake_max_ns", std::to_string(d.deadline.wake_max_ns)},
               {"exec_max_ns", std::to_string(d.deadline.exec_max_ns)},
               {"priority", std::to_string(d.priority)}};
  out.push_back(std::move(dl));

  for (int i = 0; i < d.n_sources && i < kMaxStreams; ++i) out.push_back(stream_status("source", d.sources[i]));
  for (int i = 0; i < d.n_sinks && i < kMaxStreams; ++i) out.push_back(stream_status("sink", d.sinks[i]));

  DiagStatus dds;
  dds.name = "insd: dds publisher";
  dds.level = pub.write_failures > 0 ? DiagLevel::kWarn : DiagLevel::kOk;
  dds.message = pub.write_failures > 0 ? "samples dropped by dds_write" : "ok";
  dds.values = {{"written", std::to_string(pub.written)},
                {"write_failures", std::to_string(pub.write_failures)},
                {"unconverted", std::to_string(pub.unconverted)},
                {"longest_write_ns", std::to_string(pub.longest_write_ns)}};
  out.push_back(std::move(dds));
  return out;
}

const diagnostic_msgs_msg_dds__DiagnosticArray_& DiagnosticArrayBuilder::build(std::vector<DiagStatus> statuses,
                                                                              const Utc& stamp,
                                                                              const std::string& frame_id) {
  statuses_ = std::move(statuses);
  frame_id_ = frame_id;
  c_values_.resize(statuses_.size());
  c_statuses_.resize(statuses_.size());
  for (std::size_t i = 0; i < statuses_.size(); ++i) {
    DiagStatus& s = statuses_[i];
    auto& kvs = c_values_[i];
    kvs.resize(s.values.size());
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      kvs[k].key = c_str(s.values[k].first);
      kvs[k].value = c_str(s.values[k].second);
    }
    auto& cs = c_statuses_[i];
    cs = {};
    cs.level = static_cast<std::uint8_t>(s.level);
    cs.name = c_str(s.name);
    cs.message = c_str(s.message);
    cs.hardware_id = c_str(hardware_id_);
    cs.values._buffer = kvs.data();
    cs.values._length = static_cast<std::uint32_t>(kvs.size());
    cs.values._maximum = cs.values._length;
    cs.values._release = false;
  }
  msg_ = {};
  fill_header(stamp, frame_id_, msg_.header);
  msg_.status._buffer = c_statuses_.data();
  msg_.status._length = static_cast<std::uint32_t>(c_statuses_.size());
  msg_.status._maximum = msg_.status._length;
  msg_.status._release = false;
  return msg_;
}

}  // namespace insd::dds
