// A pseudo-terminal for the serial-link tests: the master is the flight controller's end, the
// slave the device the mavlink sink opens. Close-on-exec, so an insd started after it does not
// hold the master open too (closing it here must unplug the link).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace insd::mavlink_test {

struct Pty {
  int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  std::string slave;
  Pty() {
    EXPECT_GE(master, 0);
    EXPECT_EQ(grantpt(master), 0);
    EXPECT_EQ(unlockpt(master), 0);
    slave = ptsname(master);
  }
  ~Pty() { close_master(); }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  void close_master() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  // Appends what the sink wrote since the last call.
  void drain_into(std::vector<std::uint8_t>& out) const {
    std::uint8_t buf[4096];
    for (ssize_t n; (n = read(master, buf, sizeof buf)) > 0;) out.insert(out.end(), buf, buf + n);
  }
  std::vector<std::uint8_t> drain() const {
    std::vector<std::uint8_t> out;
    drain_into(out);
    return out;
  }
};

}  // namespace insd::mavlink_test
