// Helpers for the tests that run inside the test VM (tests/vm/README.md): a raw CAN_RAW socket to
// put frames of the mbed protocol on vcan0 the way the mbed would, and running the bus tools
// (ip, i2cset, i2cget) of the VM image. Only built into the VM's test binary.
#pragma once

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "can/insd_mbed_protocol.hpp"

namespace insd::vmtest {

inline constexpr const char* kCanInterface = "vcan0";
inline constexpr const char* kI2cBus = "/dev/i2c-0";

// Runs a shell command of the VM image; returns its exit status (-1 if it could not run).
inline int run(const std::string& command) {
  const int rc = std::system(command.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Runs a command and returns its first line of output (trailing newline removed).
inline std::string output_of(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char line[256];
    if (std::fgets(line, sizeof line, p)) out = line;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// A CAN_RAW socket bound to vcan0 that sends (the sender's own frames never come back to it:
// CAN_RAW_RECV_OWN_MSGS is off, but every other socket on the interface gets them).
class CanSender {
 public:
  CanSender() {
    fd_ = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd_ < 0) { error_ = std::string("socket: ") + std::strerror(errno); return; }
    // Sending only: no frame is queued on this socket.
    setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(kCanInterface));
    if (addr.can_ifindex == 0 || bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
      error_ = std::string(kCanInterface) + ": " + std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~CanSender() { if (fd_ >= 0) ::close(fd_); }
  CanSender(const CanSender&) = delete;
  CanSender& operator=(const CanSender&) = delete;

  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }

  bool send(canid_t id, const std::uint8_t* data, std::uint8_t len) {
    can_frame f{};
    f.can_id = id;
    f.len = len;
    std::memcpy(f.data, data, len);
    return write(fd_, &f, sizeof f) == static_cast<ssize_t>(sizeof f);
  }

  // The frames of one mbed sample (time, gyro, accel, and mag when given), in the mbed's order.
  bool send_sample(std::uint16_t counter, std::uint32_t time_us, const insd_mbed::Vector3& gyro_rad_s,
                   const insd_mbed::Vector3& accel_m_s2, const insd_mbed::Vector3* mag_uT = nullptr,
                   bool skip_gyro = false) {
    std::uint8_t d[8];
    insd_mbed::SampleTime t;
    t.counter = counter;
    t.time_us = time_us;
    t.mag_in_sample = mag_uT != nullptr;
    insd_mbed::encode_sample_time(t, d);
    bool ok_all = send(insd_mbed::kIdImuTime, d, 8);
    insd_mbed::Vector3 v = gyro_rad_s;
    v.counter = counter;
    insd_mbed::encode_vector(insd_mbed::kIdImuGyro, v, d);
    if (!skip_gyro) ok_all = send(insd_mbed::kIdImuGyro, d, 8) && ok_all;
    v = accel_m_s2;
    v.counter = counter;
    insd_mbed::encode_vector(insd_mbed::kIdImuAccel, v, d);
    ok_all = send(insd_mbed::kIdImuAccel, d, 8) && ok_all;
    if (mag_uT != nullptr) {
      v = *mag_uT;
      v.counter = counter;
      insd_mbed::encode_vector(insd_mbed::kIdImuMag, v, d);
      ok_all = send(insd_mbed::kIdImuMag, d, 8) && ok_all;
    }
    return ok_all;
  }

 private:
  int fd_ = -1;
  std::string error_;
};

}  // namespace insd::vmtest
