// The "web" sink: a Foxglove WebSocket server (foxglove.websocket.v1) and the built-in dashboard
// on one HTTP port, for looking at a running insd with a browser or Foxglove, no ROS 2 needed.
//
// consume() runs on the sink's thread: it encodes a record only for channels somebody subscribed
// to and hands it to the server's own I/O thread (ws_server.hpp). Neither is the real-time
// thread; a slow client costs its own bounded queue, never the ring or another sink.
// There is no authentication: keep the port on loopback or a trusted interface.
#pragma once

#include <cstdint>
#include <string>

#include "insd/plugin.hpp"
#include "insd/web/ws_server.hpp"

namespace insd::web {

inline constexpr OptionSpec kWebOptions[] = {
    {.key = "address", .type = OptionType::kString, .default_toml = "\"127.0.0.1\"",
     .meaning = "IP address to listen on (127.0.0.1: this machine only; a board's interface address, or 0.0.0.0 for all: no authentication)"},
    {.key = "port", .type = OptionType::kInteger, .default_toml = "8765",
     .meaning = "TCP port for HTTP and WebSocket (0: the kernel picks a free one; the log says which)", .min = 0, .max = 65535},
    {.key = "max_clients", .type = OptionType::kInteger, .default_toml = "16",
     .meaning = "connections at once (HTTP and WebSocket); more are closed at once and counted", .min = 1, .max = 1024},
    {.key = "client_queue_kb", .type = OptionType::kInteger, .default_toml = "1024",
     .meaning = "send queue per WebSocket client (KiB); a client that lets it fill is disconnected and counted", .min = 16, .max = 65536},
    {.key = "max_frame_kb", .type = OptionType::kInteger, .default_toml = "64",
     .meaning = "largest message a client may send (KiB); a larger one disconnects it", .min = 1, .max = 1024},
    {.key = "www_dir", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "folder of the dashboard's files (default: share/insd/web beside the plugin's lib/insd/plugins)"},
};

class WebSink final : public Sink {
 public:
  Status configure(const PluginConfig& config) override;
  std::uint32_t wanted_kinds() const override;
  Status start() override;
  void consume(const OutputRecord& record) override;
  void stop() override;

  // For tests: the port really bound, 0 before start().
  std::uint16_t bound_port() const { return server_.bound_port(); }
  const ServerStats& stats() const { return server_.stats(); }

 private:
  void publish_health(std::int64_t t_ns);

  ServerOptions options_;
  std::string www_dir_;
  WsServer server_;
  std::string scratch_;
  Diagnostics last_diag_{};
  NavState last_nav_{};
  bool have_nav_ = false;
  bool stopped_ = false;
};

// The default dashboard folder: share/insd/web relative to the folder of the plugin library.
std::string default_www_dir();

}  // namespace insd::web
