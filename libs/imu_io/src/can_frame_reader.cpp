#include <poll.h>
#include <sys/socket.h>
#include <time.h>

#include <cerrno>
#include <cstring>

#include "insd/imu_io/can_frame_source.hpp"
#include "insd/time.hpp"

namespace insd::imu_io {

bool enable_rx_timestamps(int fd) {
  const int on = 1;
  return setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0;
}

CanReadStatus read_can_frame(int fd, int timeout_ms, CanRx& out, std::string& error) {
  pollfd p{.fd = fd, .events = POLLIN, .revents = 0};
  const int ready = poll(&p, 1, timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return CanReadStatus::kTimeout;
    error = std::string("poll: ") + std::strerror(errno);
    return CanReadStatus::kError;
  }
  if (ready == 0) return CanReadStatus::kTimeout;

  // One byte more than a frame: a larger datagram (a CAN FD frame) shows as truncated, not as
  // a classic frame.
  alignas(can_frame) unsigned char buf[sizeof(can_frame) + 1];
  alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(timespec))];
  iovec iov{.iov_base = buf, .iov_len = sizeof buf};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return CanReadStatus::kTimeout;
    if (errno == ENETDOWN || errno == ENODEV || errno == ENXIO) {
      error = std::string("recvmsg: ") + std::strerror(errno);
      return CanReadStatus::kDown;
    }
    error = std::string("recvmsg: ") + std::strerror(errno);
    return CanReadStatus::kError;
  }
  if (n == 0) return CanReadStatus::kEnd;
  if (static_cast<std::size_t>(n) != sizeof(can_frame) || (msg.msg_flags & MSG_TRUNC)) return CanReadStatus::kMalformed;
  std::memcpy(&out.frame, buf, sizeof(can_frame));

  out.kernel_timestamp = false;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      // The kernel stamps with CLOCK_REALTIME; move the stamp to the monotonic clock by the age
      // it has now, so a wall-clock step does not reach the records.
      const std::int64_t rx_real_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
      const std::int64_t age_ns = clock_ns(CLOCK_REALTIME) - rx_real_ns;
      if (rx_real_ns > 0 && age_ns >= 0 && age_ns < 10'000'000'000) {
        out.t_ns = clock_ns(CLOCK_MONOTONIC) - age_ns;
        out.kernel_timestamp = true;
      }
    }
  }
  if (!out.kernel_timestamp) out.t_ns = clock_ns(CLOCK_MONOTONIC);
  return CanReadStatus::kFrame;
}

}  // namespace insd::imu_io
