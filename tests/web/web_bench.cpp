// bench_web: what the web sink costs per client at 100 Hz, and how late the messages arrive.
//
// The sink's path without the estimator: this thread encodes a NavState, IMU, magnetometer and
// transform message every 10 ms (as the sink thread does at the 100 Hz cycle) and publishes them
// through the WsServer; N clients (threads here, raw WebSocket over loopback) subscribe and read.
// Printed per client count: CPU of the encoding thread and of the server's I/O thread ("web-io",
// from /proc), per second and per client, and the latency from publish to a client's read
// (p50/p99/max). Two subscriptions: /nav alone (the dashboard's heavy one) and every 100 Hz channel.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "insd/web/channels.hpp"
#include "insd/web/ws_server.hpp"

namespace {

using insd::web::Channel;

std::int64_t now_ns(clockid_t clock = CLOCK_MONOTONIC) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

// CPU time (ns) of this process's thread named `name` (utime + stime in clock ticks).
std::int64_t thread_cpu_ns(const char* name) {
  DIR* d = opendir("/proc/self/task");
  std::int64_t total = 0;
  const long tick = sysconf(_SC_CLK_TCK);
  while (dirent* e = d ? readdir(d) : nullptr) {
    if (e->d_name[0] == '.') continue;
    const std::string dir = std::string("/proc/self/task/") + e->d_name;
    std::ifstream comm(dir + "/comm");
    std::string c;
    std::getline(comm, c);
    if (c != name) continue;
    std::ifstream stat(dir + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    std::istringstream rest(text.substr(text.rfind(')') + 2));
    std::string field;
    long long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
      if (i == 14) utime = std::stoll(field);
      if (i == 15) stime = std::stoll(field);
    }
    total += (utime + stime) * 1'000'000'000LL / tick;
  }
  if (d) closedir(d);
  return total;
}

bool send_all(int fd, const std::string& s) {
  return ::send(fd, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
}

// A client-to-server text frame (masked with a zero key: the server unmasks it all the same).
std::string text_frame(const std::string& payload) {
  std::string f;
  f += static_cast<char>(0x81);
  if (payload.size() < 126) {
    f += static_cast<char>(0x80 | payload.size());
  } else {
    f += static_cast<char>(0x80 | 126);
    f += static_cast<char>(payload.size() >> 8);
    f += static_cast<char>(payload.size() & 0xff);
  }
  f += std::string(4, '\0');
  return f + payload;
}

struct Client {
  int fd = -1;
  std::thread reader;
  std::vector<std::int64_t> latency_ns;
  std::uint64_t messages = 0;
};

bool read_exact(int fd, void* buf, std::size_t n) {
  auto* p = static_cast<char*>(buf);
  while (n) {
    const ssize_t r = ::recv(fd, p, n, 0);
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// Reads server frames until the connection closes; binary frames carry the publish time.
void read_frames(Client& c, const std::atomic<bool>& measuring) {
  std::vector<char> payload;
  for (;;) {
    unsigned char h[2];
    if (!read_exact(c.fd, h, 2)) return;
    std::uint64_t len = h[1] & 0x7f;
    if (len == 126) {
      unsigned char e[2];
      if (!read_exact(c.fd, e, 2)) return;
      len = (static_cast<std::uint64_t>(e[0]) << 8) | e[1];
    } else if (len == 127) {
      unsigned char e[8];
      if (!read_exact(c.fd, e, 8)) return;
      len = 0;
      for (unsigned char b : e) len = (len << 8) | b;
    }
    payload.resize(len);
    if (len && !read_exact(c.fd, payload.data(), len)) return;
    if ((h[0] & 0x0f) == 0x2 && len >= 13 && measuring.load(std::memory_order_relaxed)) {
      std::uint64_t t = 0;
      for (int i = 7; i >= 0; --i) t = (t << 8) | static_cast<unsigned char>(payload[static_cast<std::size_t>(5 + i)]);
      c.latency_ns.push_back(now_ns() - static_cast<std::int64_t>(t));
      ++c.messages;
    }
  }
}

bool connect_client(Client& c, std::uint16_t port, const std::vector<Channel>& channels) {
  c.fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(c.fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return false;
  const int one = 1;
  setsockopt(c.fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  send_all(c.fd, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                 "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                 "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
  std::string head;
  char ch;
  while (head.find("\r\n\r\n") == std::string::npos && ::recv(c.fd, &ch, 1, 0) == 1) head += ch;
  if (head.find(" 101 ") == std::string::npos) return false;
  std::string subs = R"({"op":"subscribe","subscriptions":[)";
  for (std::size_t i = 0; i < channels.size(); ++i)
    subs += (i ? "," : "") + std::string(R"({"id":)") + std::to_string(i) + R"(,"channelId":)" +
            std::to_string(static_cast<unsigned>(channels[i])) + "}";
  return send_all(c.fd, text_frame(subs + "]}"));
}

struct Result {
  double encode_us_per_s = 0, io_us_per_s = 0, p50_us = 0, p99_us = 0, max_us = 0;
  std::uint64_t received = 0, expected = 0;
};

Result run(int n_clients, const std::vector<Channel>& channels, double seconds) {
  insd::web::WsServer server;
  insd::web::ServerOptions o;
  o.port = 0;
  o.max_clients = 256;
  o.files["/index.html"] = "bench";
  if (!server.start(o)) std::abort();
  std::atomic<bool> measuring{false};
  std::vector<Client> clients(static_cast<std::size_t>(n_clients));
  for (Client& c : clients) {
    if (!connect_client(c, server.bound_port(), channels)) std::abort();
    c.reader = std::thread(read_frames, std::ref(c), std::cref(measuring));
  }
  while (!std::all_of(channels.begin(), channels.end(), [&](Channel ch) { return server.has_subscribers(ch); }))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // every client's subscription in

  insd::NavState nav;
  nav.p_ned_m = {12.5, -3.25, -1.0};
  nav.v_ned_m_s = {1.5, 0.1, 0.0};
  nav.lat_deg = -0.2105;
  nav.lon_deg = -78.4889;
  nav.alt_m = 2850.0;
  nav.att_var_rad2 = nav.vel_var_m2_s2 = nav.pos_var_m2 = {1e-4, 2e-4, 3e-4};
  insd::ImuSample imu;
  imu.gyro_rad_s = {0.01, -0.02, 0.3};
  imu.accel_m_s2 = {0.1, 0.2, -9.8};
  insd::MagSample mag;
  mag.mag_uT = {27.5, -1.0, 10.6};
  std::string out;
  const auto publish = [&](Channel ch, std::int64_t t) {
    switch (ch) {
      case Channel::kNav: insd::web::encode_nav(nav, out); break;
      case Channel::kImu: imu.t_ns = t; insd::web::encode_imu(imu, out); break;
      case Channel::kMag: mag.t_ns = t; insd::web::encode_mag(mag, out); break;
      case Channel::kTransform: insd::web::encode_transform(nav, out); break;
      default: return;
    }
    server.publish(ch, t, std::move(out));
  };

  measuring = true;
  const std::int64_t io0 = thread_cpu_ns("web-io");
  std::int64_t encode_ns = 0;
  const std::int64_t period_ns = 10'000'000, t0 = now_ns();
  const auto cycles = static_cast<int>(seconds * 100.0);
  for (int k = 0; k < cycles; ++k) {
    const timespec wake{static_cast<time_t>((t0 + k * period_ns) / 1'000'000'000), static_cast<long>((t0 + k * period_ns) % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    const std::int64_t c0 = now_ns(CLOCK_THREAD_CPUTIME_ID);
    for (Channel ch : channels) publish(ch, now_ns());
    encode_ns += now_ns(CLOCK_THREAD_CPUTIME_ID) - c0;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double wall_s = static_cast<double>(now_ns() - t0) / 1e9;
  const std::int64_t io_ns = thread_cpu_ns("web-io") - io0;
  measuring = false;
  server.stop();  // closes the clients' connections: their readers end
  Result r;
  std::vector<std::int64_t> all;
  for (Client& c : clients) {
    c.reader.join();
    ::close(c.fd);
    all.insert(all.end(), c.latency_ns.begin(), c.latency_ns.end());
    r.received += c.messages;
  }
  r.expected = static_cast<std::uint64_t>(cycles) * channels.size() * clients.size();
  std::sort(all.begin(), all.end());
  const auto pct = [&](double p) { return all.empty() ? 0.0 : static_cast<double>(all[static_cast<std::size_t>(p * static_cast<double>(all.size() - 1))]) / 1e3; };
  r.p50_us = pct(0.5);
  r.p99_us = pct(0.99);
  r.max_us = all.empty() ? 0.0 : static_cast<double>(all.back()) / 1e3;
  r.encode_us_per_s = static_cast<double>(encode_ns) / 1e3 / wall_s;
  r.io_us_per_s = static_cast<double>(io_ns) / 1e3 / wall_s;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  struct Case {
    const char* name;
    std::vector<Channel> channels;
  } cases[] = {{"/nav", {Channel::kNav}},
               {"/nav+/imu+/mag+/tf", {Channel::kNav, Channel::kImu, Channel::kMag, Channel::kTransform}}};
  std::printf("bench_web: 100 Hz, %.0f s per row, loopback; CPU in us per second of run (%% of one core = /1e4)\n", seconds);
  std::printf("%-20s %7s %12s %12s %14s %9s %9s %9s %10s\n", "channels", "clients", "encode us/s", "web-io us/s",
              "io us/s/client", "p50 us", "p99 us", "max us", "received");
  for (const Case& c : cases) {
    for (int n : {1, 4, 16}) {
      const Result r = run(n, c.channels, seconds);
      std::printf("%-20s %7d %12.0f %12.0f %14.0f %9.0f %9.0f %9.0f %4.1f%%\n", c.name, n, r.encode_us_per_s,
                  r.io_us_per_s, r.io_us_per_s / n, r.p50_us, r.p99_us, r.max_us,
                  100.0 * static_cast<double>(r.received) / static_cast<double>(std::max<std::uint64_t>(1, r.expected)));
    }
  }
  return 0;
}
