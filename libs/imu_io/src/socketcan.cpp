#include "insd/imu_io/socketcan.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "can/insd_mbed_protocol.hpp"

namespace insd::imu_io {

SocketCanSource::~SocketCanSource() { close(); }

void SocketCanSource::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SocketCanSource::open() {
  close();
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    error_ = std::string("CAN_RAW socket: ") + std::strerror(errno) + " (is the can/can_raw module loaded?)";
    return false;
  }
  const auto fail = [&](const char* what) {
    error_ = interface_ + ": " + what + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  };
  const unsigned index = if_nametoindex(interface_.c_str());
  if (index == 0) return fail("no such interface");
  // Only the protocol's identifiers reach user space (standard frames, exact match).
  const can_filter filters[] = {
      {insd_mbed::kIdImuTime, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG},
      {insd_mbed::kIdImuGyro, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG},
      {insd_mbed::kIdImuAccel, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG},
      {insd_mbed::kIdImuMag, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG},
      {insd_mbed::kIdMbedStatus, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG},
  };
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, sizeof filters) < 0) return fail("CAN_RAW_FILTER");
  // Every error class, so bus-off, error-passive and controller problems reach the counters.
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) return fail("CAN_RAW_ERR_FILTER");
  if (!enable_rx_timestamps(fd)) return fail("SO_TIMESTAMPNS");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) return fail("bind");
  fd_ = fd;
  return true;
}

CanReadStatus SocketCanSource::next(CanRx& out, int timeout_ms) {
  if (fd_ < 0) {
    // Down: try again at the re-open interval, reporting a timeout meanwhile.
    poll(nullptr, 0, reopen_interval_ms_ < timeout_ms ? reopen_interval_ms_ : timeout_ms);
    if (!open()) return CanReadStatus::kTimeout;
    ++reopens_;
  }
  const CanReadStatus s = read_can_frame(fd_, timeout_ms, out, error_);
  if (s == CanReadStatus::kDown || s == CanReadStatus::kError) close();
  return s;
}

}  // namespace insd::imu_io
