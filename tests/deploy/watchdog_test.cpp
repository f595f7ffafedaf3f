// The insd binary under a fake systemd (Type=notify, WatchdogSec): NOTIFY_SOCKET is a unix
// datagram socket this test binds, WATCHDOG_USEC asks for a ping every half second. insd must
// send READY=1 once running, WATCHDOG=1 while the pipeline is healthy, none while a required
// source has gone silent (so systemd would restart it), WATCHDOG=1 again once the source is back,
// and STOPPING=1 at the end. The misbehaving source is tests/reliability's fault_source.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "run_process.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Notification {
  double t_s = 0.0;  // since the test started insd
  std::string text;
};

struct NotifiedRun {
  insd::test::ProcessResult process;
  std::vector<Notification> notes;
  // Arrival times of WATCHDOG=1, from READY=1.
  std::vector<double> pings() const {
    double ready = -1.0;
    std::vector<double> out;
    for (const auto& n : notes) {
      if (n.text == "READY=1" && ready < 0) ready = n.t_s;
      if (n.text == "WATCHDOG=1" && ready >= 0) out.push_back(n.t_s - ready);
    }
    return out;
  }
  bool said(const std::string& text) const {
    for (const auto& n : notes)
      if (n.text == text) return true;
    return false;
  }
};

// Runs insd on `source_options` (a fault_source at 200 Hz in real time) for `duration_s` with a
// watchdog of 1 s, collecting every notification.
NotifiedRun run_under_fake_systemd(const std::string& name, const std::string& source_options, double duration_s) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("insd-watchdog-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::create_directories(dir);
  const std::string config = (dir / "insd.toml").string();
  std::ofstream(config) << "[runtime]\nplugin_path = [\"" RELIABILITY_PLUGIN_DIR "\"]\nlock_memory = false\n"
                        << "[[source]]\nplugin = \"fault_source\"\nname = \"imu\"\nfast = false\nsamples = 0\n"
                        << source_options << "\n[estimator]\nprimary = \"steady_est\"\n";
  chmod(config.c_str(), 0644);

  const std::string socket_path = (dir / "notify").string();
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  socket_path.copy(address.sun_path, sizeof(address.sun_path) - 1);
  EXPECT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  setenv("NOTIFY_SOCKET", socket_path.c_str(), 1);
  setenv("WATCHDOG_USEC", "1000000", 1);
  unsetenv("WATCHDOG_PID");

  NotifiedRun run;
  const auto t0 = Clock::now();
  std::thread insd([&] {
    run.process = insd::test::run_process(
        {insd::test::insd_binary(), "--config", config, "--duration", std::to_string(duration_s)});
  });
  // Until STOPPING=1, or well past the run's end if it never comes.
  const double give_up_s = duration_s * insd::test::time_scale() + 20.0;
  while (std::chrono::duration<double>(Clock::now() - t0).count() < give_up_s) {
    pollfd waiting{fd, POLLIN, 0};
    if (poll(&waiting, 1, 100) != 1) continue;
    char buffer[512];
    const ssize_t n = recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) continue;
    run.notes.push_back({std::chrono::duration<double>(Clock::now() - t0).count(),
                         std::string(buffer, static_cast<std::size_t>(n))});
    if (run.notes.back().text == "STOPPING=1") break;
  }
  insd.join();
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  close(fd);
  std::filesystem::remove_all(dir);
  return run;
}

double longest_gap_s(const std::vector<double>& pings) {
  double gap = 0.0;
  for (std::size_t i = 1; i < pings.size(); ++i) gap = std::max(gap, pings[i] - pings[i - 1]);
  return gap;
}

TEST(Watchdog, FedEveryHalfIntervalWhileThePipelineIsHealthy) {
  const NotifiedRun r = run_under_fake_systemd("healthy", "", 6.0);
  EXPECT_EQ(r.process.exit_code, 0) << r.process.output;
  EXPECT_TRUE(r.said("READY=1"));
  EXPECT_TRUE(r.said("STOPPING=1"));
  const auto pings = r.pings();
  // WATCHDOG_USEC = 1 s: a ping every 0.5 s, so about 12 in 6 s; never a gap systemd would punish.
  EXPECT_GE(pings.size(), 8u);
  EXPECT_LT(longest_gap_s(pings), 0.9 * insd::test::time_scale());
}

TEST(Watchdog, StopsWhileARequiredSourceIsSilentAndResumesWhenItIsBack) {
  // From 3 s on, nothing comes from the required IMU for 5 s; then it goes on.
  const NotifiedRun r = run_under_fake_systemd("stall", "fault = \"stall\"\nfault_at = 600\nstall_s = 5.0", 12.0);
  EXPECT_EQ(r.process.exit_code, 0) << r.process.output;
  const auto pings = r.pings();
  std::cout << "WATCHDOG=1 at (s after READY=1):";
  for (double t : pings) std::cout << ' ' << std::fixed << std::setprecision(2) << t;
  std::cout << '\n';
  ASSERT_GE(pings.size(), 3u);
  // Fed before the stall...
  EXPECT_LT(pings.front(), 1.5);
  // ...not for most of it: the source is stale 1 s after its last sample (4 intervals, at least
  // 1 s), which the next Diagnostics (1 s) reports; it is fresh again at 8 s.
  EXPECT_GE(longest_gap_s(pings), 2.5) << "the watchdog was fed while the required source was silent";
  for (double t : pings) EXPECT_FALSE(t > 5.2 && t < 7.8) << "WATCHDOG=1 at " << t << " s, during the stall";
  // ...and again once it is back.
  EXPECT_GT(pings.back(), 8.5);
  EXPECT_TRUE(r.said("STOPPING=1"));
}

}  // namespace
