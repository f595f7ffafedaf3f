// The web server alone (no insd): it binds where told, says why when it cannot, and serves only
// the dashboard's files and its counters.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include "insd/web/ws_server.hpp"

namespace {

using insd::web::ServerOptions;
using insd::web::WsServer;

std::string http_get(std::uint16_t port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::send(fd, request.data(), request.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(request.size())) {
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) reply.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return reply;
}

ServerOptions options() {
  ServerOptions o;
  o.port = 0;
  o.files["/index.html"] = "<p>insd</p>";
  return o;
}

TEST(WebServer, PortZeroBindsAFreePortAndABusyPortIsAnError) {
  WsServer a;
  ASSERT_TRUE(a.start(options()).is_ok());
  EXPECT_NE(a.bound_port(), 0);
  EXPECT_EQ(a.bound_address(), "127.0.0.1");
  ServerOptions same = options();
  same.port = a.bound_port();
  WsServer b;
  const insd::Status s = b.start(same);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("cannot listen on 127.0.0.1:" + std::to_string(a.bound_port())), std::string::npos) << s.message();
  ServerOptions bad = options();
  bad.address = "localhost:80";
  EXPECT_NE(b.start(bad).message().find("not an IP address"), std::string::npos);
}

TEST(WebServer, ServesTheDashboardItsCountersAndNothingElse) {
  WsServer server;
  ASSERT_TRUE(server.start(options()).is_ok());
  const std::uint16_t port = server.bound_port();
  const std::string index = http_get(port, "GET / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_NE(index.find("200 OK"), std::string::npos) << index;
  EXPECT_NE(index.find("<p>insd</p>"), std::string::npos);
  EXPECT_NE(index.find("text/html"), std::string::npos);
  const std::string stats = http_get(port, "GET /stats.json HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_NE(stats.find("\"http_requests\":2"), std::string::npos) << stats;
  EXPECT_NE(http_get(port, "GET /../index.html HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n").find("404"), std::string::npos);
  EXPECT_NE(http_get(port, "PUT / HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\nConnection: close\r\n\r\n").find("405"), std::string::npos);
  server.stop();
  server.stop();  // idempotent
}

}  // namespace
