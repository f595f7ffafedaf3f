// SystemdNotifier against a fake NOTIFY_SOCKET: a unix datagram socket the test binds, as systemd
// does for a Type=notify unit.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "insd/system/systemd_notifier.hpp"

namespace {

class FakeNotifySocket : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("insd-notify-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "notify").string();
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(fd_, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    ASSERT_LT(path_.size(), sizeof(address.sun_path));
    path_.copy(address.sun_path, path_.size());
    ASSERT_EQ(bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
    setenv("NOTIFY_SOCKET", path_.c_str(), 1);
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
  void TearDown() override {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
    if (fd_ >= 0) close(fd_);
    std::filesystem::remove_all(dir_);
  }

  // The next datagram, or nothing within `timeout_ms`.
  std::optional<std::string> receive(int timeout_ms = 2000) const {
    pollfd waiting{fd_, POLLIN, 0};
    if (poll(&waiting, 1, timeout_ms) != 1) return std::nullopt;
    char buffer[4096];
    const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
    if (n < 0) return std::nullopt;
    return std::string(buffer, static_cast<std::size_t>(n));
  }

  std::filesystem::path dir_;
  std::string path_;
  int fd_ = -1;
};

TEST_F(FakeNotifySocket, ReadyArrivesAsReady1) {
  insd::sys::SystemdNotifier notifier;
  EXPECT_TRUE(notifier.enabled());
  notifier.ready();
  EXPECT_EQ(receive(), "READY=1");
}

TEST_F(FakeNotifySocket, WatchdogStoppingAndReloadingArriveInOrder) {
  insd::sys::SystemdNotifier notifier;
  notifier.watchdog();
  notifier.reloading();
  notifier.stopping();
  EXPECT_EQ(receive(), "WATCHDOG=1");
  EXPECT_EQ(receive(), "RELOADING=1");
  EXPECT_EQ(receive(), "STOPPING=1");
}

TEST_F(FakeNotifySocket, StatusTextArrivesOnOneLine) {
  insd::sys::SystemdNotifier notifier;
  notifier.status("running: ekf primary\n3 misses");
  EXPECT_EQ(receive(), "STATUS=running: ekf primary 3 misses");
}

TEST_F(FakeNotifySocket, WatchdogIntervalComesFromWatchdogUsec) {
  setenv("WATCHDOG_USEC", "2000000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  insd::sys::SystemdNotifier notifier;
  EXPECT_EQ(notifier.watchdog_interval_ns(), 2'000'000'000);
}

TEST_F(FakeNotifySocket, WatchdogMeantForAnotherProcessIsOff) {
  setenv("WATCHDOG_USEC", "2000000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  insd::sys::SystemdNotifier notifier;
  EXPECT_EQ(notifier.watchdog_interval_ns(), 0);
}

TEST_F(FakeNotifySocket, WatchdogIntervalIsZeroWithoutWatchdogUsec) {
  insd::sys::SystemdNotifier notifier;
  EXPECT_EQ(notifier.watchdog_interval_ns(), 0);
}

TEST_F(FakeNotifySocket, EverythingIsANoOpWithoutNotifySocket) {
  unsetenv("NOTIFY_SOCKET");
  setenv("WATCHDOG_USEC", "2000000", 1);
  insd::sys::SystemdNotifier notifier;
  EXPECT_FALSE(notifier.enabled());
  EXPECT_EQ(notifier.watchdog_interval_ns(), 0);
  notifier.ready();
  notifier.watchdog();
  notifier.status("nobody listens");
  EXPECT_EQ(receive(100), std::nullopt);
}

}  // namespace
