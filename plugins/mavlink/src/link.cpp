#include "insd/mavlink_sink/link.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <spdlog/spdlog.h>

namespace insd::mavlink_sink {

std::string Link::describe() const {
  if (settings_.transport == Transport::kUdp) return "udp " + settings_.host + ":" + std::to_string(settings_.port);
  return "serial " + settings_.serial_device + " at " + std::to_string(settings_.baud) + " baud";
}

bool Link::open(std::int64_t now_ns) {
  ++counters_.open_attempts;
  if (settings_.transport == Transport::kUdp) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const std::string port = std::to_string(settings_.port);
    const int rc = getaddrinfo(settings_.host.c_str(), port.c_str(), &hints, &found);
    if (rc != 0 || found == nullptr) {
      fail(std::string("cannot resolve the host (") + gai_strerror(rc) + ")", 0, now_ns);
      return false;
    }
    fd_ = ::socket(found->ai_family, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    const int err = errno;
    if (fd_ >= 0) {
      addr_len_ = static_cast<unsigned>(std::min<std::size_t>(found->ai_addrlen, sizeof(addr_)));
      std::memcpy(addr_, found->ai_addr, addr_len_);
    }
    freeaddrinfo(found);
    if (fd_ < 0) {
      fail("cannot create a UDP socket", err, now_ns);
      return false;
    }
  } else {
    // The NMEA receiver's port class: raw 8N1, no flow control, O_NONBLOCK, O_NOCTTY.
    std::string error;
    if (!serial_.open(settings_.serial_device, static_cast<int>(settings_.baud), error)) {
      fail(error, 0, now_ns);
      return false;
    }
    fd_ = serial_.fd();
  }
  if (down_reported_) {
    ++counters_.recoveries;
    spdlog::info("mavlink: {} up again ({} frames dropped while down so far)", describe(), counters_.frames_dropped_down);
  }
  down_reported_ = false;
  backoff_s_ = 0.0;
  return true;
}

void Link::fail(const std::string& what, int err, std::int64_t now_ns) {
  close();
  backoff_s_ = backoff_s_ <= 0.0 ? settings_.retry_min_s : std::min(backoff_s_ * 2.0, settings_.retry_max_s);
  next_attempt_ns_ = now_ns + static_cast<std::int64_t>(backoff_s_ * 1e9);
  if (!down_reported_) {
    down_reported_ = true;
    ++counters_.outages;
    spdlog::warn("mavlink: {}: {}{}{}; retrying after {:g} s, backing off to every {:g} s", describe(), what,
                 err != 0 ? ": " : "", err != 0 ? std::strerror(err) : "", settings_.retry_min_s,
                 settings_.retry_max_s);
  }
}

void Link::close() {
  if (settings_.transport == Transport::kSerial) serial_.close();
  else if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void Link::send(std::span<const std::uint8_t> frame, std::int64_t now_ns) {
  if (fd_ < 0 && (now_ns < next_attempt_ns_ || !open(now_ns))) {
    ++counters_.frames_dropped_down;
    return;
  }
  ssize_t n;
  if (settings_.transport == Transport::kUdp)
    n = ::sendto(fd_, frame.data(), frame.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(addr_), addr_len_);
  else
    n = ::write(fd_, frame.data(), frame.size());
  if (n == static_cast<ssize_t>(frame.size())) {
    ++counters_.frames_sent;
    return;
  }
  if (n >= 0) {  // part of the frame went out: the receiver drops it on its CRC and resyncs
    ++counters_.frames_dropped_busy;
    return;
  }
  const int err = errno;
  // A full buffer, or nobody listening yet on a UDP port (an ICMP error reported on a later
  // send): that frame is lost, the link is not broken.
  if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR ||
      (settings_.transport == Transport::kUdp && err == ECONNREFUSED)) {
    ++counters_.frames_dropped_busy;
    return;
  }
  ++counters_.frames_dropped_down;
  fail("write failed", err, now_ns);
}

}  // namespace insd::mavlink_sink
