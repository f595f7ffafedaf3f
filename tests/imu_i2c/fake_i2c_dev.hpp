// A fake /dev/i2c-N at the ioctl level, for LinuxI2cTransport's I2C_RDWR mode: i2c-stub (the
// kernel's simulated adapter in tests/vm) speaks SMBus only, so the I2C_RDWR path is tested
// here instead, against the register-map chip models (sim_chips.hpp).
//
// The test binary defines ioctl() itself (fake_i2c_dev.cpp), which the executable's definition
// makes the one every caller in the process reaches. Requests on the fake node's file (a scratch
// file; recognised by device and inode) are served here: I2C_RDWR's struct i2c_rdwr_ioctl_data is
// checked the way the i2c core checks it (message count, lengths, buffers, flags) and its messages
// become transfers on a SimI2cBus: [reg] then a read of n bytes joined by a repeated start is a
// register read of n bytes; a single [reg, value] write is a register write. A device's NACK or
// I/O error comes back as the errno Linux adapters give (ENXIO, EIO), and any other request on
// the node (I2C_SLAVE, I2C_SMBUS) is recorded and refused, since the rdwr mode must not use them.
// Every other file descriptor goes to the kernel unchanged.
#pragma once

#include <linux/i2c-dev.h>
#include <linux/i2c.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim_i2c_bus.hpp"

namespace insd::test {

// One ioctl request the fake node received, as the kernel would see it.
struct FakeIoctl {
  unsigned long request = 0;
  std::vector<i2c_msg> msgs;  // for I2C_RDWR: the messages (their buffers are the caller's)
  int result = 0;             // what ioctl returned (-1 with errno set on failure)
};

class FakeI2cDev {
 public:
  // Creates the scratch node and routes its ioctls to `bus` until destroyed (one at a time).
  explicit FakeI2cDev(SimI2cBus& bus);
  ~FakeI2cDev();
  FakeI2cDev(const FakeI2cDev&) = delete;
  FakeI2cDev& operator=(const FakeI2cDev&) = delete;

  const std::string& path() const { return path_; }
  const std::vector<FakeIoctl>& calls() const { return calls_; }
  void clear_calls() { calls_.clear(); }
  // The next I2C_RDWR fails with this errno before reaching the bus (an adapter timing out).
  int fail_next_errno = 0;

  // Called by the interposed ioctl(): true when `fd` is the fake node (then `result` is set).
  static bool serve(int fd, unsigned long request, void* arg, int& result);

 private:
  int handle(unsigned long request, void* arg);
  int rdwr(const i2c_rdwr_ioctl_data& data);

  SimI2cBus& bus_;
  std::string path_;
  unsigned long dev_ = 0, ino_ = 0;
  std::vector<FakeIoctl> calls_;
};

}  // namespace insd::test
