#include "insd/web/web_sink.hpp"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace insd::web {
namespace {

constexpr std::uintmax_t kMaxFileBytes = 4u << 20;  // the dashboard is a few tens of kB

Status load_files(const std::string& dir, std::map<std::string, std::string>& files) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return Status::error("web: dashboard folder '" + dir + "' does not exist (www_dir)");
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec) || entry.file_size(ec) > kMaxFileBytes) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    files["/" + entry.path().filename().string()] = content.str();
  }
  if (!files.count("/index.html")) return Status::error("web: no index.html in '" + dir + "'");
  return Status::ok();
}

}  // namespace

std::string default_www_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&default_www_dir), &info) == 0 || info.dli_fname == nullptr) return "";
  // <prefix>/lib/insd/plugins/libinsd_web.so -> <prefix>/share/insd/web (build and install trees alike)
  const std::filesystem::path lib = std::filesystem::absolute(info.dli_fname);
  return (lib.parent_path().parent_path().parent_path().parent_path() / "share" / "insd" / "web").string();
}

Status WebSink::configure(const PluginConfig& config) {
  const toml::table& o = config.options;
  options_.address = o["address"].value_or(std::string("127.0.0.1"));
  options_.port = static_cast<std::uint16_t>(o["port"].value_or(std::int64_t{8765}));
  options_.max_clients = static_cast<std::size_t>(o["max_clients"].value_or(std::int64_t{16}));
  options_.queue_bytes = static_cast<std::size_t>(o["client_queue_kb"].value_or(std::int64_t{1024})) * 1024u;
  options_.max_frame_bytes = static_cast<std::size_t>(o["max_frame_kb"].value_or(std::int64_t{64})) * 1024u;
  www_dir_ = o["www_dir"].value_or(std::string());
  if (www_dir_.empty()) {
    www_dir_ = default_www_dir();
  } else if (std::filesystem::path(www_dir_).is_relative() && !config.config_path.empty()) {
    www_dir_ = (std::filesystem::path(config.config_path).parent_path() / www_dir_).string();
  }
  return Status::ok();
}

std::uint32_t WebSink::wanted_kinds() const {
  return kind_bit(RecordKind::kImu) | kind_bit(RecordKind::kMag) | kind_bit(RecordKind::kGnss) |
         kind_bit(RecordKind::kNav) | kind_bit(RecordKind::kDiagnostics);
}

Status WebSink::start() {
  if (Status s = load_files(www_dir_, options_.files); !s) return s;
  if (Status s = server_.start(options_); !s) return Status::error("web: " + s.message());
  const std::string a = server_.bound_address();
  const std::string host = a.find(':') == std::string::npos ? a : "[" + a + "]";  // IPv6 in a URL
  spdlog::info("web: dashboard at http://{}:{}/ (Foxglove: ws://{}:{})", host, server_.bound_port(), host,
               server_.bound_port());
  return Status::ok();
}

void WebSink::publish_health(std::int64_t t_ns) {
  if (!server_.has_subscribers(Channel::kHealth)) return;
  encode_health(last_diag_, last_nav_, scratch_);
  server_.publish(Channel::kHealth, t_ns, std::move(scratch_));
}

void WebSink::consume(const OutputRecord& r) {
  // Each payload is moved into the hand-over; scratch_ starts again empty (moved-from).
  switch (r.kind) {
    case RecordKind::kImu:
      if (!server_.has_subscribers(Channel::kImu)) return;
      encode_imu(r.imu, scratch_);
      server_.publish(Channel::kImu, r.imu.t_ns, std::move(scratch_));
      return;
    case RecordKind::kMag:
      if (!server_.has_subscribers(Channel::kMag)) return;
      encode_mag(r.mag, scratch_);
      server_.publish(Channel::kMag, r.mag.t_ns, std::move(scratch_));
      return;
    case RecordKind::kGnss:
      if (server_.has_subscribers(Channel::kGnss) && encode_gnss_location(r.gnss, scratch_))
        server_.publish(Channel::kGnss, r.gnss.t_ns, std::move(scratch_));
      if (server_.has_subscribers(Channel::kGnssStatus)) {
        encode_gnss_status(r.gnss, scratch_);
        server_.publish(Channel::kGnssStatus, r.gnss.t_ns, std::move(scratch_));
      }
      return;
    case RecordKind::kNav: {
      const NavState& n = r.nav;
      const bool health_changed = !have_nav_ || n.active != last_nav_.active ||
                                  n.failovers != last_nav_.failovers || n.health != last_nav_.health;
      last_nav_ = n;
      have_nav_ = true;
      if (server_.has_subscribers(Channel::kNav)) {
        encode_nav(n, scratch_);
        server_.publish(Channel::kNav, n.t_ns, std::move(scratch_));
      }
      if (server_.has_subscribers(Channel::kNavLocation) && encode_nav_location(n, scratch_))
        server_.publish(Channel::kNavLocation, n.t_ns, std::move(scratch_));
      if (server_.has_subscribers(Channel::kTransform) && encode_transform(n, scratch_))
        server_.publish(Channel::kTransform, n.t_ns, std::move(scratch_));
      if (health_changed) publish_health(n.t_ns);
      return;
    }
    case RecordKind::kDiagnostics:
      last_diag_ = r.diag;
      if (server_.has_subscribers(Channel::kDiagnostics)) {
        encode_diagnostics(r.diag, scratch_);
        server_.publish(Channel::kDiagnostics, r.diag.t_ns, std::move(scratch_));
      }
      publish_health(r.diag.t_ns);
      return;
    default:
      return;
  }
}

void WebSink::stop() {
  if (stopped_) return;
  stopped_ = true;
  server_.stop();
  const ServerStats& s = server_.stats();
  spdlog::info("web: {} connections ({} WebSocket), {} refused at max_clients, {} disconnected for not reading, "
               "{} bad frames, {} bad requests, {} subscribes to unknown channels, {} messages sent, {} dropped "
               "behind the server thread",
               s.connections.load(), s.ws_clients.load(), s.refused_full.load(), s.dropped_slow.load(),
               s.bad_frames.load(), s.bad_requests.load(), s.unknown_channel.load(), s.messages_sent.load(),
               s.handover_dropped.load());
}

}  // namespace insd::web
