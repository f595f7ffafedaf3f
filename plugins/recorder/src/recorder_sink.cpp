#include "insd/recorder/recorder_sink.hpp"

#include <cmath>
#include <cstring>
#include <fstream>

#include <spdlog/spdlog.h>

#include "insd/asl/dataset_info.hpp"
#include "insd/asl/nav_csv.hpp"
#include "insd/fixed_name.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/option_view.hpp"
#include "insd/recorder/nmea_writer.hpp"
#include "insd/recorder/number_format.hpp"

namespace insd::recorder {

namespace {

void put3(std::string& r, const Vec3& v, bool empty_nan) {
  for (const double x : v) {
    r += ',';
    append_double(r, x, empty_nan);
  }
}

std::string nav_header() {
  std::string h = "#timestamp [ns]";
  for (const asl::NavColumn& c : asl::kNavColumns) {
    h += ',';
    h += c.name;
    h += " [";
    h += c.unit;
    h += ']';
  }
  return h + '\n';
}

// A name field must not break the CSV.
void append_name(std::string& r, std::string_view name) {
  for (const char c : name) r += (c == ',' || c == '\n' || c == '\r' || c == ';') ? '_' : c;
}

}  // namespace

Status RecorderSink::configure(const PluginConfig& config) {
  // Every value the given one or the declared default (kRecorderOptions); the runtime validated them.
  const Options o(config.options, kRecorderOptions);
  const std::optional<std::string> path = o.has("path") ? std::optional{o.text("path")} : std::nullopt;
  if (!path || path->empty()) return Status::error("option 'path' (the output folder) is required");
  path_ = *path;
  raw_ = o.flag("raw");
  config_copy_ = o.maybe_text("config_copy").value_or(std::string(config.config_path));  // default: this run's
  site_ = config.site;
  return Status::ok();
}

std::uint32_t RecorderSink::wanted_kinds() const {
  std::uint32_t k = kind_bit(RecordKind::kNav) | kind_bit(RecordKind::kDiagnostics);
  if (raw_) {
    k |= kind_bit(RecordKind::kImu) | kind_bit(RecordKind::kMag) | kind_bit(RecordKind::kGnss) |
         kind_bit(RecordKind::kTruth) | kind_bit(RecordKind::kBaro);
  }
  return k;
}

Status RecorderSink::start() {
  try {
    std::error_code ec;
    std::filesystem::create_directories(path_, ec);
    if (ec) return Status::error("cannot create '" + path_.string() + "': " + ec.message());
    auto open = [&](BufferedFile& f, const std::filesystem::path& rel, std::string_view header) -> Status {
      if (!f.open(path_ / rel)) return Status::error("cannot write '" + (path_ / rel).string() + "'");
      f.row() += header;
      f.commit();
      return Status::ok();
    };
    if (Status s = open(nav_, "nav0/data.csv", nav_header()); !s) return s;
    if (Status s = open(diag_, "diagnostics0/data.csv",
                        "#timestamp [ns],cycles [],misses [],skipped_periods [],longest_miss_run [],"
                        "wake_mean [ns],wake_max [ns],exec_mean [ns],exec_max [ns],realtime [hex],priority [],"
                        "active [],failovers [],failover_reason [],primary_health [hex],fallback_health [hex],"
                        "primary [],fallback [],sources [name:in/consumed/dropped/malformed/rate_hz;...],"
                        "sinks [name:in/consumed/dropped/malformed/rate_hz;...]\n");
        !s) {
      return s;
    }
    if (raw_) {
      if (Status s = open(imu_, "imu0/data.csv",
                          "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                          "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n");
          !s) {
        return s;
      }
      if (Status s = open(mag_, "mag0/data.csv", "#timestamp [ns],m_x [uT],m_y [uT],m_z [uT]\n"); !s) return s;
      if (Status s = open(gnss_, "gnss0/nmea.log", ""); !s) return s;
      // The form replay reads back (replay_data.hpp).
      if (Status s = open(baro_, "baro0/data.csv", "#timestamp [ns],pressure [Pa],temperature [degC]\n"); !s) return s;
      if (Status s = open(truth_, "state_groundtruth_estimate0/data.csv",
                          "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
                          "q_RS_z [],v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],moving []\n");
          !s) {
        return s;
      }
    }
    if (!config_copy_.empty()) {
      std::filesystem::copy_file(config_copy_, path_ / "config.toml",
                                 std::filesystem::copy_options::overwrite_existing, ec);
      if (ec) return Status::error("cannot copy the config '" + config_copy_ + "': " + ec.message());
    }
    started_ = true;
    return Status::ok();
  } catch (const std::exception& e) {
    return Status::error(std::string("recorder start: ") + e.what());
  }
}

void RecorderSink::consume(const OutputRecord& r) {
  if (!started_) return;
  try {
    switch (r.kind) {
      case RecordKind::kNav: write_nav(r.nav); break;
      case RecordKind::kDiagnostics: write_diag(r.diag); break;
      case RecordKind::kImu: if (raw_) write_imu(r.imu); break;
      case RecordKind::kMag: if (raw_) write_mag(r.mag); break;
      case RecordKind::kGnss: if (raw_) write_gnss(r.gnss); break;
      case RecordKind::kTruth: if (raw_) write_truth(r.truth); break;
      case RecordKind::kBaro: if (raw_) write_baro(r.baro); break;
      default: break;
    }
  } catch (const std::exception&) {
    ++errors_;  // out of memory for a row: the row is lost, the recording goes on
  }
  report_failures();
}

// Once per file: a full disk must not flood the journal with a line per record.
void RecorderSink::report_failures() {
  for (BufferedFile* f : files()) {
    if (!f->failed() || f->failure_reported()) continue;
    f->mark_failure_reported();
    spdlog::error("recorder: cannot write {}: {}; it stays valid up to its last complete row, "
                  "later rows are dropped and counted", f->path().string(), std::strerror(f->error()));
  }
}

std::uint64_t RecorderSink::dropped_rows() const {
  std::uint64_t n = 0;
  for (const BufferedFile* f : {&nav_, &diag_, &imu_, &mag_, &gnss_, &truth_, &baro_}) n += f->dropped_rows();
  return n;
}

void RecorderSink::write_nav(const NavState& n) {
  std::string& r = nav_.row();
  append_int(r, n.t_ns);
  put3(r, n.p_ned_m, true);
  for (const double q : n.q_nb) {
    r += ',';
    append_double(r, q, true);
  }
  put3(r, n.v_ned_m_s, true);
  put3(r, {n.lat_deg, n.lon_deg, n.alt_m}, true);
  put3(r, {navmath::rad_to_deg(n.euler_rad[0]), navmath::rad_to_deg(n.euler_rad[1]),
           navmath::rad_to_deg(n.euler_rad[2])}, true);
  put3(r, n.gyro_bias_rad_s, true);
  put3(r, n.accel_bias_m_s2, true);
  put3(r, n.att_var_rad2, true);
  put3(r, n.vel_var_m2_s2, true);
  put3(r, n.pos_var_m2, true);
  r += ',';
  if (n.utc_ns != 0) append_int(r, n.utc_ns);
  r += ',';
  append_name(r, name_view(n.estimator));
  r += ',';
  append_int(r, n.active);
  r += ',';
  append_int(r, n.failovers);
  r += ',';
  append_hex(r, n.health);
  r += ',';
  append_hex(r, n.validity);
  r += ',';
  append_int(r, n.failover_reason);
  // ABI 5 columns, after the older ones (asl/nav_csv.hpp); NaN (not known yet) stays empty.
  for (const double x : {n.alt_msl_m, n.height_above_takeoff_m, n.height_above_takeoff_var_m2,
                         n.wind_ned_m_s[0], n.wind_ned_m_s[1]}) {
    r += ',';
    append_double(r, x, true);
  }
  r += ',';
  append_int(r, n.reset_counter);
  // ABI 6: the alignment.
  r += ',';
  append_int(r, n.alignment);
  r += ',';
  append_hex(r, n.alignment_wait);
  // ABI 6: the local position (empty until the estimator keeps one).
  put3(r, n.odom_ned_m, true);
  r += '\n';
  nav_.commit();
}

void RecorderSink::write_diag(const Diagnostics& d) {
  std::string& r = diag_.row();
  const DeadlineStats& s = d.deadline;
  append_int(r, d.t_ns);
  for (const std::int64_t v : {static_cast<std::int64_t>(s.cycles), static_cast<std::int64_t>(s.misses),
                               static_cast<std::int64_t>(s.skipped_periods),
                               static_cast<std::int64_t>(s.longest_miss_run), s.wake_mean_ns, s.wake_max_ns,
                               s.exec_mean_ns, s.exec_max_ns}) {
    r += ',';
    append_int(r, v);
  }
  r += ',';
  append_hex(r, d.realtime);
  for (const std::int64_t v : {std::int64_t{d.priority}, std::int64_t{d.active}, std::int64_t{d.failovers},
                               std::int64_t{d.failover_reason}}) {
    r += ',';
    append_int(r, v);
  }
  r += ',';
  append_hex(r, d.primary_health);
  r += ',';
  append_hex(r, d.fallback_health);
  r += ',';
  append_name(r, name_view(d.primary));
  r += ',';
  append_name(r, name_view(d.fallback));
  auto streams = [&r](const StreamStats* st, std::uint8_t n) {
    r += ',';
    for (int i = 0; i < n && i < kMaxStreams; ++i) {
      if (i > 0) r += ';';
      append_name(r, name_view(st[i].name));
      r += ':';
      append_int(r, static_cast<std::int64_t>(st[i].records_in));
      r += '/';
      append_int(r, static_cast<std::int64_t>(st[i].consumed));
      r += '/';
      append_int(r, static_cast<std::int64_t>(st[i].dropped));
      r += '/';
      append_int(r, static_cast<std::int64_t>(st[i].malformed));
      r += '/';
      append_float(r, st[i].rate_hz);
    }
  };
  streams(d.sources, d.n_sources);
  streams(d.sinks, d.n_sinks);
  r += '\n';
  diag_.commit();
}

void RecorderSink::write_imu(const ImuSample& s) {
  std::string& r = imu_.row();
  append_int(r, s.t_ns);
  put3(r, s.gyro_rad_s, false);
  put3(r, s.accel_m_s2, false);
  r += '\n';
  imu_.commit();
  if (imu_count_++ == 0) imu_first_ns_ = s.t_ns;
  imu_last_ns_ = s.t_ns;
}

void RecorderSink::write_mag(const MagSample& s) {
  std::string& r = mag_.row();
  append_int(r, s.t_ns);
  put3(r, s.mag_uT, false);
  r += '\n';
  mag_.commit();
}

void RecorderSink::write_baro(const BaroSample& s) {
  std::string& r = baro_.row();
  append_int(r, s.t_ns);
  r += ',';
  append_double(r, s.pressure_pa, true);
  r += ',';
  append_double(r, s.temperature_degc, true);
  r += '\n';
  baro_.commit();
}

void RecorderSink::write_gnss(const GnssFix& f) {
  std::string& r = gnss_.row();
  append_int(r, f.t_ns);
  r += ',';
  r += gga_sentence(f);
  r += '\n';
  append_int(r, f.t_ns);
  r += ',';
  r += rmc_sentence(f);
  r += '\n';
  if ((f.flags & kGnssHasVerticalVelocity) != 0) {
    append_int(r, f.t_ns);
    r += ',';
    r += pubx_position_sentence(f);
    r += '\n';
  }
  gnss_.commit();
}

void RecorderSink::write_truth(const Truth& t) {
  std::string& r = truth_.row();
  append_int(r, t.t_ns);
  const bool att = (t.flags & kTruthHasAttitude) != 0;
  put3(r, (t.flags & kTruthHasPosition) != 0 ? t.p_ned_m : kNaN3, false);
  for (const double q : t.q_nb) {
    r += ',';
    append_double(r, att ? q : kNaN, false);
  }
  put3(r, (t.flags & kTruthHasVelocity) != 0 ? t.v_ned_m_s : kNaN3, false);
  r += (t.flags & kTruthMoving) != 0 ? ",1\n" : ",0\n";
  truth_.commit();
  truth_has_position_ = truth_has_position_ || (t.flags & kTruthHasPosition) != 0;
  ++truth_count_;
}

void RecorderSink::write_dataset_toml() {
  std::ofstream out(path_ / "dataset.toml");
  out.precision(17);
  out << "# Recorded by insd's recorder sink: replay it with the \"replay\" source, score it with insd-eval.\n";
  out << "name = \"" << path_.filename().string() << "\"\n";
  out << "body_frame = \"" << asl::to_string(site_.body_frame) << "\"\n";
  // The IMU chip the source named: a replay's estimators take its noise preset again.
  if (!name_view(site_.imu_model).empty()) out << "imu_model = \"" << name_view(site_.imu_model) << "\"\n";
  out << "world_frame = \"NED\"          # truth q is body -> NED, position NED metres from [origin]\n";
  if (truth_count_ > 0) out << "truth = \"" << (truth_has_position_ ? "navigation" : "orientation") << "\"\n";
  if (imu_count_ > 1 && imu_last_ns_ > imu_first_ns_) {
    out << "imu_rate_hz = "
        << static_cast<double>(imu_count_ - 1) * 1e9 / static_cast<double>(imu_last_ns_ - imu_first_ns_) << "\n";
  }
  const Vec3& f = site_.field_ned_uT;
  if (std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2])) {
    out << "magnetic_field_uT = [" << f[0] << ", " << f[1] << ", " << f[2] << "]\n";
  }
  if (std::isfinite(site_.declination_rad)) {
    out << "magnetic_declination_deg = " << navmath::rad_to_deg(site_.declination_rad) << "\n";
  }
  // The receiver's wander as the source declared it (a replay's estimator models it again; left
  // out, a replay would take the receiver's error as white, which the live run did not).
  if (std::isfinite(site_.gnss_error_tau_s) && std::isfinite(site_.gnss_error_sigma_m)) {
    out << "gnss_error_tau_s = " << site_.gnss_error_tau_s << "\ngnss_error_sigma_m = " << site_.gnss_error_sigma_m
        << "\n";
  }
  if (std::isfinite(site_.origin_lat_deg) && std::isfinite(site_.origin_lon_deg)) {
    out << "\n[origin]\nlat_deg = " << site_.origin_lat_deg << "\nlon_deg = " << site_.origin_lon_deg
        << "\nalt_m = " << (std::isfinite(site_.origin_alt_m) ? site_.origin_alt_m : 0.0) << "\n";
  }
  if (!out) ++errors_;
}

void RecorderSink::flush() {
  for (BufferedFile* f : files()) {
    if (f->is_open() && !f->flush()) ++errors_;
  }
  report_failures();
}

void RecorderSink::stop() {
  if (!started_) return;
  flush();
  try {
    write_dataset_toml();  // the frames of nav0 too, so insd-eval can check them
  } catch (const std::exception&) {
    ++errors_;
  }
  for (BufferedFile* f : files()) f->close();
  report_failures();
  if (const std::uint64_t dropped = dropped_rows(); dropped > 0)
    spdlog::warn("recorder: {} row(s) not recorded after write errors in {}", dropped, path_.string());
  started_ = false;
}

}  // namespace insd::recorder
