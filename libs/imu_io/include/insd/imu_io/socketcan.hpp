// The SocketCAN transport: a CAN_RAW socket bound to one interface (can0), filtered in the kernel
// to the mbed protocol's identifiers, with error frames enabled and kernel receive timestamps.
// When the interface goes down (ENETDOWN, or it disappears) the socket is closed and re-opened
// every `reopen_interval_ms` until the interface is back; the downtime shows as a counter gap.
#pragma once

#include <cstdint>
#include <string>

#include "insd/imu_io/can_frame_source.hpp"

namespace insd::imu_io {

class SocketCanSource final : public CanFrameSource {
 public:
  SocketCanSource(std::string interface, int reopen_interval_ms)
      : interface_(std::move(interface)), reopen_interval_ms_(reopen_interval_ms) {}
  ~SocketCanSource() override;
  SocketCanSource(const SocketCanSource&) = delete;
  SocketCanSource& operator=(const SocketCanSource&) = delete;

  // Opens the socket; on failure `error()` says why (no such interface, no CAN support, ...).
  bool open();
  CanReadStatus next(CanRx& out, int timeout_ms) override;
  const std::string& error() const override { return error_; }
  std::uint64_t reopens() const { return reopens_; }

 private:
  void close();

  std::string interface_;
  int reopen_interval_ms_;
  int fd_ = -1;
  std::uint64_t reopens_ = 0;
  std::string error_;
};

}  // namespace insd::imu_io
