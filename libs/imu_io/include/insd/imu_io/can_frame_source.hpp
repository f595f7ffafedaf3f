// Where CAN frames come from: a SocketCAN socket, a socketpair standing in for one, or a candump
// log. The decoder above sees only CanRx records, so live traffic, test traffic and recorded
// traffic all go through the same assembly code.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <string>

namespace insd::imu_io {

struct CanRx {
  can_frame frame{};
  std::int64_t t_ns = 0;          // receive time, CLOCK_MONOTONIC (or the log's clock in a replay)
  bool kernel_timestamp = false;  // t_ns came from SO_TIMESTAMPNS, not from reading the clock
};

enum class CanReadStatus : std::uint8_t {
  kFrame,      // `out` holds a frame
  kTimeout,    // nothing within the timeout
  kMalformed,  // something arrived that is not a classic CAN frame (wrong size, bad log line)
  kDown,       // the interface went down (ENETDOWN): re-open later
  kEnd,        // the peer closed / the log is exhausted
  kError,      // other error; `error` says what
};

class CanFrameSource {
 public:
  virtual ~CanFrameSource() = default;
  virtual CanReadStatus next(CanRx& out, int timeout_ms) = 0;
  virtual const std::string& error() const = 0;
  // A replay knows its own pace: sources that can run as fast as the consumer takes them.
  virtual bool as_fast_as_possible() const { return false; }
};

// Reads one struct can_frame from `fd` (a CAN_RAW socket or a SOCK_SEQPACKET socketpair) with
// poll + recvmsg, taking the kernel's SO_TIMESTAMPNS receive time when there is one (converted
// from CLOCK_REALTIME to CLOCK_MONOTONIC) and the current monotonic time otherwise.
CanReadStatus read_can_frame(int fd, int timeout_ms, CanRx& out, std::string& error);

// Turns on SO_TIMESTAMPNS on fd (CAN and UNIX sockets both support it). Returns false on failure.
bool enable_rx_timestamps(int fd);

// A frame source over a caller-owned fd (tests: one end of a socketpair).
class FdCanSource final : public CanFrameSource {
 public:
  explicit FdCanSource(int fd) : fd_(fd) { enable_rx_timestamps(fd_); }
  CanReadStatus next(CanRx& out, int timeout_ms) override { return read_can_frame(fd_, timeout_ms, out, error_); }
  const std::string& error() const override { return error_; }

 private:
  int fd_;
  std::string error_;
};

}  // namespace insd::imu_io
