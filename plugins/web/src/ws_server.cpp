#include "insd/web/ws_server.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "insd/web/json_writer.hpp"

namespace insd::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
// Messages handed to the I/O thread and not yet delivered: past this the sink thread drops
// (a bound on the hand-over's memory when the I/O thread is starved).
constexpr std::size_t kMaxPendingHandovers = 4096;
constexpr auto kHttpTimeout = std::chrono::seconds(10);
constexpr int kSendBufferBytes = 128 * 1024;

enum class Refusal : int { kFull, kSlow, kFrame, kHttp, kRequest, kChannel, kHandover, kCount };

}  // namespace

class WsSession;

// What every connection of one server shares; touched on the I/O thread only, except the atomics.
struct Shared {
  Shared(ServerStats& s, const ServerOptions& o) : stats(s), options(o) {}
  ServerStats& stats;
  const ServerOptions& options;
  std::string server_info;
  std::string advertise;
  std::vector<std::weak_ptr<WsSession>> sessions;
  std::array<std::atomic<int>, kChannelCount> subscribers{};
  std::atomic<std::size_t> open_connections{0};
  std::array<std::atomic<bool>, static_cast<int>(Refusal::kCount)> reported{};
  const WsServer* server = nullptr;

  // Each kind of refusal is logged once per run (then only counted): a hostile client cannot
  // fill the log.
  void report_once(Refusal r, const std::string& message) {
    if (!reported[static_cast<int>(r)].exchange(true))
      spdlog::warn("web: {} (reported once; /stats.json counts every one)", message);
  }
};

namespace {

// Holds one of the max_clients places while its connection lives (HTTP, then WebSocket).
class ConnectionSlot {
 public:
  explicit ConnectionSlot(Shared& s) : s_(&s) { s_->open_connections.fetch_add(1); }
  ConnectionSlot(ConnectionSlot&& o) noexcept : s_(o.s_) { o.s_ = nullptr; }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(ConnectionSlot&&) = delete;
  ~ConnectionSlot() {
    if (s_) s_->open_connections.fetch_sub(1);
  }

 private:
  Shared* s_;
};

std::string status_message(int level, std::string_view message) {
  std::string out;
  JsonWriter w(out);
  w.begin_object().field_str("op", "status").field_int("level", level).field_str("message", message).end_object();
  return out;
}

bool offers_subprotocol(std::string_view header) {
  // A comma-separated list of tokens.
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    std::string_view token = header.substr(0, comma);
    while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
    while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
    if (token == kSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

std::string_view content_type(std::string_view path) {
  if (path.ends_with(".html")) return "text/html; charset=utf-8";
  if (path.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (path.ends_with(".css")) return "text/css; charset=utf-8";
  if (path.ends_with(".json")) return "application/json";
  if (path.ends_with(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

}  // namespace

// One Foxglove client. Its queue and subscriptions are the I/O thread's alone.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, Shared& shared, ConnectionSlot&& slot)
      : ws_(std::move(socket)), shared_(shared), slot_(std::move(slot)) {}

  ~WsSession() {
    release_subscriptions();
    if (accepted_) shared_.stats.ws_now.fetch_sub(1);
  }

  void start(http::request<http::string_body> request) {
    // A small kernel send buffer: a client that stops reading fills its own queue (and is
    // dropped) within seconds, instead of parking megabytes in the kernel first.
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(net::socket_base::send_buffer_size(kSendBufferBytes), ignored);
    ws_.set_option(websocket::stream_base::timeout{std::chrono::seconds(10), std::chrono::seconds(30), true});
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::server, "insd");
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
    }));
    ws_.read_message_max(shared_.options.max_frame_bytes);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  // A data message on channel c (from the I/O thread's hand-over).
  void deliver(Channel c, std::int64_t t_ns, const std::shared_ptr<const std::string>& payload) {
    const std::optional<std::uint32_t>& sub = sub_of_channel_[index(c)];
    if (closed_ || !sub) return;
    Out o;
    o.binary = true;
    o.header[0] = 0x01;  // Message Data: opcode, subscription id (u32 LE), timestamp ns (u64 LE), payload
    for (int i = 0; i < 4; ++i) o.header[static_cast<std::size_t>(1 + i)] = static_cast<std::uint8_t>(*sub >> (8 * i));
    const auto t = static_cast<std::uint64_t>(t_ns);
    for (int i = 0; i < 8; ++i) o.header[static_cast<std::size_t>(5 + i)] = static_cast<std::uint8_t>(t >> (8 * i));
    o.payload = payload;
    if (enqueue(std::move(o))) shared_.stats.messages_sent.fetch_add(1, std::memory_order_relaxed);
  }

  // Disconnects at once (no close handshake: the client may be the one not reading).
  void abort() {
    if (closed_) return;
    closed_ = true;
    release_subscriptions();
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

 private:
  struct Out {
    bool binary = false;
    std::array<std::uint8_t, 13> header{};
    std::shared_ptr<const std::string> payload;
    std::size_t bytes() const { return payload->size() + (binary ? header.size() : 0); }
  };

  static std::size_t index(Channel c) { return static_cast<std::size_t>(c) - kFirstChannel; }

  void on_accept(beast::error_code ec) {
    if (ec) {
      shared_.stats.bad_requests.fetch_add(1);
      shared_.report_once(Refusal::kHttp, "a WebSocket handshake failed: " + ec.message());
      return;
    }
    accepted_ = true;
    shared_.stats.ws_clients.fetch_add(1);
    shared_.stats.ws_now.fetch_add(1);
    shared_.sessions.push_back(weak_from_this());
    send_text(shared_.server_info);
    send_text(shared_.advertise);
    do_read();
  }

  void do_read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (closed_) return;
    if (ec) {
      // Beast's websocket category holds the protocol violations (oversized message, bad opcode,
      // unmasked frame...); `closed` is a client's orderly close, a socket error its departure.
      const bool violation = ec.category() == beast::error_code(websocket::error::closed).category() &&
                             ec != websocket::error::closed;
      if (violation) {
        shared_.stats.bad_frames.fetch_add(1);
        shared_.report_once(Refusal::kFrame, "a client sent a WebSocket frame it may not (" + ec.message() +
                                                 "): disconnected");
      }
      abort();
      return;
    }
    if (ws_.got_text()) {
      handle_request(beast::buffers_to_string(in_.data()));
    } else {
      shared_.stats.bad_frames.fetch_add(1);
      shared_.report_once(Refusal::kFrame, "a client sent a binary message: this server takes none (read-only)");
      send_text(status_message(2, "binary client messages are not accepted: this server is read-only"));
    }
    in_.consume(in_.size());
    if (!closed_) do_read();
  }

  void refuse(int level, const std::string& message) {
    shared_.stats.bad_requests.fetch_add(1);
    shared_.report_once(Refusal::kRequest, "a client request was refused: " + message);
    send_text(status_message(level, message));
  }

  // subscribe and unsubscribe only: the server is read-only (no clientPublish, parameters, services).
  void handle_request(const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return refuse(2, "malformed request: not a JSON object");
    const auto op = j.find("op");
    if (op == j.end() || !op->is_string()) return refuse(2, "malformed request: no \"op\"");
    const std::string& name = op->get_ref<const std::string&>();
    if (name == "subscribe") return subscribe(j);
    if (name == "unsubscribe") return unsubscribe(j);
    refuse(1, "op \"" + name.substr(0, 64) + "\" is not supported: this server is read-only");
  }

  void subscribe(const nlohmann::json& j) {
    const auto subs = j.find("subscriptions");
    if (subs == j.end() || !subs->is_array()) return refuse(2, "subscribe: \"subscriptions\" must be an array");
    for (const nlohmann::json& s : *subs) {
      const auto id = s.is_object() ? s.find("id") : s.end();
      const auto ch = s.is_object() ? s.find("channelId") : s.end();
      if (!s.is_object() || id == s.end() || ch == s.end() || !id->is_number_unsigned() || !ch->is_number_unsigned() ||
          id->get<std::uint64_t>() > 0xffffffffu) {
        refuse(2, "subscribe: each subscription needs unsigned \"id\" and \"channelId\"");
        continue;
      }
      const auto sub_id = static_cast<std::uint32_t>(id->get<std::uint64_t>());
      const std::uint64_t channel_id = ch->get<std::uint64_t>();
      if (!is_channel(channel_id)) {
        shared_.stats.unknown_channel.fetch_add(1);
        shared_.report_once(Refusal::kChannel, "a client subscribed to channel " + std::to_string(channel_id) +
                                                   ", which does not exist");
        send_text(status_message(1, "subscribe: channel " + std::to_string(channel_id) + " does not exist"));
        continue;
      }
      const auto c = static_cast<Channel>(channel_id);
      if (subs_.count(sub_id)) {
        refuse(2, "subscribe: subscription id " + std::to_string(sub_id) + " is in use");
        continue;
      }
      if (sub_of_channel_[index(c)]) {
        refuse(1, "subscribe: already subscribed to channel " + std::to_string(channel_id));
        continue;
      }
      subs_.emplace(sub_id, c);
      sub_of_channel_[index(c)] = sub_id;
      shared_.subscribers[index(c)].fetch_add(1);
    }
  }

  void unsubscribe(const nlohmann::json& j) {
    const auto ids = j.find("subscriptionIds");
    if (ids == j.end() || !ids->is_array()) return refuse(2, "unsubscribe: \"subscriptionIds\" must be an array");
    for (const nlohmann::json& id : *ids) {
      const auto it = id.is_number_unsigned() ? subs_.find(static_cast<std::uint32_t>(id.get<std::uint64_t>())) : subs_.end();
      if (it == subs_.end()) {
        refuse(1, "unsubscribe: no such subscription");
        continue;
      }
      sub_of_channel_[index(it->second)].reset();
      shared_.subscribers[index(it->second)].fetch_sub(1);
      subs_.erase(it);
    }
  }

  void release_subscriptions() {
    for (const auto& [id, c] : subs_) shared_.subscribers[index(c)].fetch_sub(1);
    subs_.clear();
    sub_of_channel_.fill(std::nullopt);
  }

  void send_text(std::string text) {
    Out o;
    o.payload = std::make_shared<const std::string>(std::move(text));
    enqueue(std::move(o));
  }

  // False when the client was disconnected instead: its queue would hold more than queue_bytes.
  bool enqueue(Out o) {
    if (closed_) return false;
    if (queued_bytes_ + o.bytes() > shared_.options.queue_bytes) {
      shared_.stats.dropped_slow.fetch_add(1);
      shared_.report_once(Refusal::kSlow, "a client did not read its messages fast enough: its queue (" +
                                              std::to_string(shared_.options.queue_bytes) +
                                              " bytes) was full, disconnected");
      abort();
      return false;
    }
    queued_bytes_ += o.bytes();
    queue_.push_back(std::move(o));
    if (!writing_) do_write();
    return true;
  }

  void do_write() {
    writing_ = true;
    const Out& o = queue_.front();
    ws_.binary(o.binary);
    auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_write(ec); };
    if (o.binary) {
      ws_.async_write(std::array<net::const_buffer, 2>{net::buffer(o.header), net::buffer(*o.payload)}, std::move(done));
    } else {
      ws_.async_write(net::buffer(*o.payload), std::move(done));
    }
  }

  void on_write(beast::error_code ec) {
    writing_ = false;
    if (ec || closed_) {
      abort();
      return;
    }
    queued_bytes_ -= queue_.front().bytes();
    queue_.pop_front();
    if (!queue_.empty()) do_write();
  }

  websocket::stream<beast::tcp_stream> ws_;
  Shared& shared_;
  ConnectionSlot slot_;
  beast::flat_buffer in_;
  std::deque<Out> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  bool closed_ = false;
  bool accepted_ = false;
  std::map<std::uint32_t, Channel> subs_;
  std::array<std::optional<std::uint32_t>, kChannelCount> sub_of_channel_{};
};

namespace {

// A plain HTTP connection: the dashboard's files and /stats.json, or the upgrade to WebSocket.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Shared& shared, ConnectionSlot&& slot)
      : stream_(std::move(socket)), shared_(shared), slot_(std::move(slot)) {}

  void run() { do_read(); }

 private:
  void do_read() {
    parser_.emplace();
    parser_->header_limit(8 * 1024);
    parser_->body_limit(8 * 1024);
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      if (ec != http::error::end_of_stream && ec != beast::error::timeout && ec != net::error::operation_aborted &&
          ec != net::error::connection_reset) {
        shared_.stats.bad_requests.fetch_add(1);
        shared_.report_once(Refusal::kHttp, "a malformed HTTP request was refused: " + ec.message());
      }
      close();
      return;
    }
    http::request<http::string_body> req = parser_->release();
    if (websocket::is_upgrade(req)) {
      if (!offers_subprotocol(req[http::field::sec_websocket_protocol])) {
        shared_.stats.bad_requests.fetch_add(1);
        shared_.report_once(Refusal::kHttp, "a WebSocket client did not offer the foxglove.websocket.v1 subprotocol");
        return respond(req, http::status::bad_request, "text/plain", "WebSocket subprotocol foxglove.websocket.v1 required\n");
      }
      stream_.expires_never();
      std::make_shared<WsSession>(stream_.release_socket(), shared_, std::move(slot_))->start(std::move(req));
      return;
    }
    shared_.stats.http_requests.fetch_add(1);
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return respond(req, http::status::method_not_allowed, "text/plain", "read-only: GET only\n");
    std::string_view target = req.target();
    target = target.substr(0, target.find('?'));
    if (target == "/") target = "/index.html";
    if (target == "/stats.json") return respond(req, http::status::ok, "application/json", shared_.server->stats_json());
    const auto file = shared_.options.files.find(std::string(target));
    if (file == shared_.options.files.end()) return respond(req, http::status::not_found, "text/plain", "not found\n");
    respond(req, http::status::ok, content_type(target), file->second);
  }

  void respond(const http::request<http::string_body>& req, http::status status, std::string_view type,
               std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req.version());
    res->set(http::field::server, "insd");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    res->keep_alive(req.keep_alive() && status == http::status::ok);
    res->body() = req.method() == http::verb::head ? std::string() : std::move(body);
    res->prepare_payload();
    stream_.expires_after(kHttpTimeout);
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || !res->keep_alive()) return self->close();
      self->do_read();
    });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.socket().close(ignored);
  }

  beast::tcp_stream stream_;
  Shared& shared_;
  ConnectionSlot slot_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

struct WsServer::Impl {
  Impl(ServerStats& stats, const ServerOptions& o) : options(o), shared(stats, options) {}
  // Declared in destruction order: the I/O context (and the sessions its handlers still own) goes
  // before the state they refer to.
  ServerOptions options;
  Shared shared;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::optional<net::executor_work_guard<net::io_context::executor_type>> work;
  std::thread thread;
  std::atomic<std::size_t> pending{0};
  tcp::endpoint bound;

  void do_accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
      if (!ec) {
        shared.stats.connections.fetch_add(1);
        if (shared.open_connections.load() >= options.max_clients) {
          shared.stats.refused_full.fetch_add(1);
          shared.report_once(Refusal::kFull, "a connection was refused: max_clients (" +
                                                 std::to_string(options.max_clients) + ") are connected");
          beast::error_code ignored;
          socket.close(ignored);
        } else {
          std::make_shared<HttpSession>(std::move(socket), shared, ConnectionSlot(shared))->run();
        }
      }
      do_accept();
    });
  }

  void close_all() {
    beast::error_code ignored;
    acceptor.close(ignored);
    for (const auto& w : shared.sessions)
      if (auto s = w.lock()) s->abort();
    shared.sessions.clear();
  }
};

WsServer::WsServer() = default;
WsServer::~WsServer() { stop(); }

Status WsServer::start(const ServerOptions& options) {
  impl_ = std::make_unique<Impl>(stats_, options);
  impl_->shared.server = this;
  Impl& m = *impl_;
  beast::error_code ec;
  const net::ip::address address = net::ip::make_address(options.address, ec);
  if (ec) return Status::error("address '" + options.address + "' is not an IP address: " + ec.message());
  const tcp::endpoint endpoint(address, options.port);
  m.acceptor.open(endpoint.protocol(), ec);
  if (!ec) m.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(endpoint, ec);
  if (!ec) m.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    const std::string where = options.address + ":" + std::to_string(options.port);
    impl_.reset();
    return Status::error("cannot listen on " + where + ": " + ec.message());
  }
  m.bound = m.acceptor.local_endpoint();

  JsonWriter w(m.shared.server_info);
  w.begin_object().field_str("op", "serverInfo").field_str("name", "insd");
  w.key("capabilities").begin_array().end_array();
  w.key("metadata").begin_object().field_str("read_only", "true").end_object();
  w.field_str("sessionId", std::to_string(std::chrono::system_clock::now().time_since_epoch().count()));
  w.end_object();
  m.shared.advertise = advertise_message();

  m.do_accept();
  m.work.emplace(net::make_work_guard(m.ioc));
  m.thread = std::thread([&m] {
    pthread_setname_np(pthread_self(), "web-io");  // top/ps -L name it; bench_web reads its CPU time
    m.ioc.run();
  });
  return Status::ok();
}

void WsServer::stop() {
  if (!impl_) return;
  Impl& m = *impl_;
  if (m.thread.joinable()) {
    net::post(m.ioc, [&m] {
      m.close_all();
      m.work.reset();
      m.ioc.stop();
    });
    m.thread.join();
  }
  impl_.reset();
}

std::string WsServer::bound_address() const { return impl_ ? impl_->bound.address().to_string() : std::string(); }
std::uint16_t WsServer::bound_port() const { return impl_ ? impl_->bound.port() : 0; }

bool WsServer::has_subscribers(Channel c) const {
  return impl_ && impl_->shared.subscribers[static_cast<std::size_t>(c) - kFirstChannel].load(std::memory_order_relaxed) > 0;
}

void WsServer::publish(Channel c, std::int64_t t_ns, std::string payload) {
  if (!impl_) return;
  Impl& m = *impl_;
  if (m.pending.load(std::memory_order_relaxed) >= kMaxPendingHandovers) {
    stats_.handover_dropped.fetch_add(1, std::memory_order_relaxed);
    m.shared.report_once(Refusal::kHandover, "the web server's thread fell behind: messages dropped");
    return;
  }
  m.pending.fetch_add(1, std::memory_order_relaxed);
  auto shared_payload = std::make_shared<const std::string>(std::move(payload));
  net::post(m.ioc, [&m, c, t_ns, p = std::move(shared_payload)] {
    m.pending.fetch_sub(1, std::memory_order_relaxed);
    auto& sessions = m.shared.sessions;
    std::erase_if(sessions, [](const std::weak_ptr<WsSession>& w) { return w.expired(); });
    for (std::size_t i = 0; i < sessions.size(); ++i)  // deliver may disconnect (never erases)
      if (auto s = sessions[i].lock()) s->deliver(c, t_ns, p);
  });
}

std::string WsServer::stats_json() const {
  std::string out;
  JsonWriter w(out);
  const ServerStats& s = stats_;
  w.begin_object();
  w.field_uint("connections", s.connections.load()).field_uint("refused_full", s.refused_full.load());
  w.field_uint("ws_clients", s.ws_clients.load()).field_uint("ws_now", s.ws_now.load());
  w.field_uint("dropped_slow", s.dropped_slow.load()).field_uint("bad_frames", s.bad_frames.load());
  w.field_uint("bad_requests", s.bad_requests.load()).field_uint("unknown_channel", s.unknown_channel.load());
  w.field_uint("http_requests", s.http_requests.load()).field_uint("messages_sent", s.messages_sent.load());
  w.field_uint("handover_dropped", s.handover_dropped.load());
  w.end_object();
  return out;
}

}  // namespace insd::web
