#include "insd/dds/insd_messages.hpp"

#include <algorithm>
#include <cstring>

#include "insd/fixed_name.hpp"

namespace insd::dds {
namespace {

template <std::size_t N>
void copy_array(const std::array<double, N>& from, double (&to)[N]) {
  std::copy(from.begin(), from.end(), to);
}

void fill_stamp(std::int64_t t_ns, const Utc& utc, insd_msg_Stamp& out) {
  out.t_mono_ns = t_ns;
  out.utc_ns = utc.utc_ns;
  out.utc_source = static_cast<std::uint8_t>(utc.source);
}

void fill_stream(const StreamStats& s, insd_msg_StreamStats& out) {
  out = {};
  copy_name(out.name, s.name);  // bounded IDL strings are char[N + 1]
  out.records_in = s.records_in;
  out.consumed = s.consumed;
  out.dropped = s.dropped;
  out.malformed = s.malformed;
  out.rate_hz = s.rate_hz;
  out.age_ns = s.age_ns;
  out.flags = s.flags;
}

}  // namespace

void fill_nav_state(const NavState& nav, const Utc& fallback, insd_msg_NavState& out) {
  out = {};
  Utc utc = fallback;
  if (nav.utc_ns != 0) {
    utc = {nav.utc_ns, (nav.validity & kNavUtcFromGnss) != 0 ? UtcSource::kGnss : UtcSource::kRealtime};
  }
  fill_stamp(nav.t_ns, utc, out.stamp);
  copy_array(nav.q_nb, out.q_nb);
  copy_array(nav.euler_rad, out.euler_rad);
  copy_array(nav.rate_rad_s, out.rate_rad_s);
  copy_array(nav.v_ned_m_s, out.v_ned_m_s);
  copy_array(nav.p_ned_m, out.p_ned_m);
  out.lat_deg = nav.lat_deg;
  out.lon_deg = nav.lon_deg;
  out.alt_m = nav.alt_m;
  out.origin_lat_deg = nav.origin_lat_deg;
  out.origin_lon_deg = nav.origin_lon_deg;
  out.origin_alt_m = nav.origin_alt_m;
  copy_array(nav.gyro_bias_rad_s, out.gyro_bias_rad_s);
  copy_array(nav.accel_bias_m_s2, out.accel_bias_m_s2);
  copy_array(nav.att_var_rad2, out.att_var_rad2);
  copy_array(nav.vel_var_m2_s2, out.vel_var_m2_s2);
  copy_array(nav.pos_var_m2, out.pos_var_m2);
  copy_array(nav.gyro_bias_var, out.gyro_bias_var);
  copy_array(nav.accel_bias_var, out.accel_bias_var);
  out.accel_test_ratio = nav.accel_test_ratio;
  out.mag_test_ratio = nav.mag_test_ratio;
  out.gnss_pos_test_ratio = nav.gnss_pos_test_ratio;
  out.gnss_vel_test_ratio = nav.gnss_vel_test_ratio;
  out.health = nav.health;
  out.validity = nav.validity;
  out.active = nav.active;
  out.failover_reason = nav.failover_reason;
  out.failovers = nav.failovers;
  copy_name(out.estimator, nav.estimator);
}

void fill_insd_diagnostics(const Diagnostics& d, const Utc& stamp, const PublisherCounts& pub,
                           DiagnosticsStorage& storage, insd_msg_Diagnostics& out) {
  out = {};
  fill_stamp(d.t_ns, stamp, out.stamp);
  const DeadlineStats& s = d.deadline;
  insd_msg_DeadlineStats& o = out.deadline;
  o.period_ns = s.period_ns;
  o.cycles = s.cycles;
  o.misses = s.misses;
  o.skipped_periods = s.skipped_periods;
  o.longest_miss_run = s.longest_miss_run;
  o.wake_min_ns = s.wake_min_ns;
  o.wake_mean_ns = s.wake_mean_ns;
  o.wake_max_ns = s.wake_max_ns;
  o.exec_min_ns = s.exec_min_ns;
  o.exec_mean_ns = s.exec_mean_ns;
  o.exec_max_ns = s.exec_max_ns;
  std::copy(std::begin(s.wake_hist), std::end(s.wake_hist), o.wake_hist);
  std::copy(std::begin(s.exec_hist), std::end(s.exec_hist), o.exec_hist);

  const auto n_sources = std::min<std::uint32_t>(d.n_sources, kMaxStreams);
  const auto n_sinks = std::min<std::uint32_t>(d.n_sinks, kMaxStreams);
  for (std::uint32_t i = 0; i < n_sources; ++i) fill_stream(d.sources[i], storage.sources[i]);
  for (std::uint32_t i = 0; i < n_sinks; ++i) fill_stream(d.sinks[i], storage.sinks[i]);
  out.sources = {kMaxStreams, n_sources, storage.sources.data(), false};
  out.sinks = {kMaxStreams, n_sinks, storage.sinks.data(), false};

  out.realtime = d.realtime;
  out.priority = d.priority;
  out.active = d.active;
  out.failover_reason = d.failover_reason;
  out.failovers = d.failovers;
  out.primary_health = d.primary_health;
  out.fallback_health = d.fallback_health;
  copy_name(out.primary, d.primary);
  copy_name(out.fallback, d.fallback);
  out.publisher.written = pub.written;
  out.publisher.write_failures = pub.write_failures;
  out.publisher.unconverted = pub.unconverted;
}

}  // namespace insd::dds
