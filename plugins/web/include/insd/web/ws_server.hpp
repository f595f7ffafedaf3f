// The web sink's server: HTTP (the dashboard's files, /stats.json) and the Foxglove WebSocket
// protocol (foxglove.websocket.v1) on one port, with Boost.Beast on one I/O thread of its own.
//
// Threads: start() opens the port and starts the I/O thread; publish() is called from the sink
// thread and hands the message to the I/O thread (a bounded hand-over: when the I/O thread
// falls behind, messages are dropped and counted, the sink thread never waits). Everything about
// sessions (their queues, subscriptions) lives on the I/O thread only.
//
// Limits: at most max_clients connections (more are closed at once, counted); each WebSocket
// client has a send queue of at most queue_bytes: a client that does not read fast enough is
// disconnected when its queue would overflow (counted), so it costs no more than its queue.
// Frames a client sends are at most max_frame_bytes (a larger one closes that client); the
// server reads only subscribe and unsubscribe, answers anything else with a status message:
// nothing a client sends changes what insd computes.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "insd/plugin.hpp"
#include "insd/web/channels.hpp"

namespace insd::web {

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;
  std::size_t max_clients = 16;
  std::size_t queue_bytes = 1u << 20;
  std::size_t max_frame_bytes = 64u << 10;
  std::map<std::string, std::string> files;  // URL path -> content (the dashboard)
};

// Counters, readable from any thread (the sink logs them at stop; /stats.json serves them).
struct ServerStats {
  std::atomic<std::uint64_t> connections{0};        // TCP connections accepted
  std::atomic<std::uint64_t> refused_full{0};       // closed at once: max_clients reached
  std::atomic<std::uint64_t> ws_clients{0};         // WebSocket handshakes completed
  std::atomic<std::uint64_t> ws_now{0};             // WebSocket clients connected now
  std::atomic<std::uint64_t> dropped_slow{0};       // disconnected: send queue full
  std::atomic<std::uint64_t> bad_frames{0};         // oversized or broken WebSocket frames, binary frames
  std::atomic<std::uint64_t> bad_requests{0};       // unparsable JSON, unknown op, bad subscribe
  std::atomic<std::uint64_t> unknown_channel{0};    // subscribe requests for channels that do not exist
  std::atomic<std::uint64_t> http_requests{0};
  std::atomic<std::uint64_t> messages_sent{0};      // data messages queued to clients
  std::atomic<std::uint64_t> handover_dropped{0};   // messages the I/O thread was too far behind for
};

class WsServer {
 public:
  WsServer();
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  // Binds and listens (port 0: the kernel picks one), then starts the I/O thread.
  Status start(const ServerOptions& options);
  // Closes every connection and joins the I/O thread. Idempotent.
  void stop();

  // The address really bound (port resolved).
  std::string bound_address() const;
  std::uint16_t bound_port() const;

  // From the sink thread: any client subscribed to this channel? (skip encoding when not)
  bool has_subscribers(Channel c) const;
  // From the sink thread: send payload on channel c, stamped t_ns, to each subscriber.
  void publish(Channel c, std::int64_t t_ns, std::string payload);

  const ServerStats& stats() const { return stats_; }
  std::string stats_json() const;

 private:
  ServerStats stats_;  // before impl_: the sessions Impl owns count into it until they are gone
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace insd::web
