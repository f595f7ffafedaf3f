// Where MAVLink frames go: a UDP destination or a serial port (a flight controller's TELEM port,
// raw 8N1 through termios). Write-only: insd reads nothing back, so nothing a flight controller
// sends can change what insd computes.
//
// A link that fails (cannot open, a write error such as EIO when a USB adapter is pulled) is
// closed and reopened after a back-off that doubles from retry_min_s to retry_max_s; the failure
// is reported once per outage and the recovery once. Frames offered while down are dropped and
// counted. Writes never block: a serial port whose buffer is full drops that frame (counted),
// so a stalled link cannot stall the sink thread either.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "serial_port.hpp"  // plugins/gps_nmea: the same raw serial port

namespace insd::mavlink_sink {

enum class Transport : std::uint8_t { kUdp, kSerial };

struct LinkSettings {
  Transport transport = Transport::kUdp;
  std::string host = "127.0.0.1";
  std::uint16_t port = 14550;
  std::string serial_device;
  std::uint32_t baud = 921600;
  double retry_min_s = 0.5;
  double retry_max_s = 8.0;
};

struct LinkCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_dropped_down = 0;  // offered while the link was down
  std::uint64_t frames_dropped_busy = 0;  // serial buffer full (EAGAIN)
  std::uint64_t outages = 0;              // failures reported (one per outage)
  std::uint64_t recoveries = 0;           // reopened after an outage
  std::uint64_t open_attempts = 0;
};

class Link {
 public:
  explicit Link(LinkSettings settings) : settings_(std::move(settings)) {}
  ~Link() { close(); }
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  // Sends one frame, (re)opening the link first when due. now_ns: CLOCK_MONOTONIC.
  void send(std::span<const std::uint8_t> frame, std::int64_t now_ns);
  bool up() const { return fd_ >= 0; }
  const LinkCounters& counters() const { return counters_; }
  std::string describe() const;

 private:
  bool open(std::int64_t now_ns);
  void fail(const std::string& what, int err, std::int64_t now_ns);
  void close();

  LinkSettings settings_;
  gps_nmea::SerialPort serial_;
  int fd_ = -1;  // the UDP socket or serial_.fd()
  std::int64_t next_attempt_ns_ = 0;
  double backoff_s_ = 0.0;
  bool down_reported_ = false;
  LinkCounters counters_{};
  unsigned char addr_[128] = {};  // sockaddr_storage of the UDP destination
  unsigned addr_len_ = 0;
};

}  // namespace insd::mavlink_sink
