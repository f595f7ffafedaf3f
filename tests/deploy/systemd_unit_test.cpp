// deploy/insd.service: `systemd-analyze verify` accepts it with ExecStart pointed at the built
// insd, and it keeps the settings the real-time design depends on.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using insd::deploy_test::quoted;
using insd::deploy_test::run;

std::string unit_text() {
  std::ifstream in(fs::path(insd::deploy_test::env_or_empty("INSD_SOURCE_DIR")) / "deploy/insd.service");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SystemdUnit, SystemdAnalyzeVerifyAcceptsIt) {
  const auto tool = run("command -v systemd-analyze");
  ASSERT_EQ(tool.exit_code, 0) << "systemd-analyze is missing: apt-get install systemd (this test must not be skipped)";
  const std::string unit = unit_text();
  ASSERT_FALSE(unit.empty()) << "deploy/insd.service not found under INSD_SOURCE_DIR";
  const fs::path insd = fs::path(insd::deploy_test::env_or_empty("INSD_BIN_DIR")) / "insd";
  ASSERT_TRUE(fs::exists(insd)) << insd << " not built";

  // A copy whose ExecStart names the built binary: verify checks that the command exists.
  const fs::path dir = fs::temp_directory_path() / ("insd-unit-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "insd.service")
      << std::regex_replace(unit, std::regex("ExecStart=/usr/bin/insd"), "ExecStart=" + insd.string());
  const auto verify = run("cd " + quoted(dir.string()) + " && SYSTEMD_LOG_LEVEL=info systemd-analyze verify " +
                          quoted((dir / "insd.service").string()));
  fs::remove_all(dir);
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
  // verify only warns (exit 0) about unknown keys and bad values: treat those as failures too.
  for (const char* complaint : {"Unknown key", "ignoring", "Failed to parse", "Invalid", "not executable"})
    EXPECT_EQ(verify.output.find(complaint), std::string::npos) << verify.output;
}

TEST(SystemdUnit, LeavesThreadPrioritiesToInsdAndGrantsTheRealtimeCapabilities) {
  const std::string unit = unit_text();
  ASSERT_FALSE(unit.empty());
  // Directives, not comments: the comment explaining why is allowed to name them.
  const auto directive = [&](const std::string& key) {
    return std::regex_search(unit, std::regex("(^|\n)" + key + "=([^\n]*)"));
  };
  EXPECT_FALSE(directive("CPUSchedulingPolicy")) << "Cyclone's threads would inherit SCHED_FIFO";
  EXPECT_FALSE(std::regex_search(unit, std::regex("(^|\n)RestrictRealtime=(yes|true)"))) << "forbids SCHED_FIFO";
  EXPECT_TRUE(std::regex_search(unit, std::regex("\nAmbientCapabilities=.*CAP_SYS_NICE")));
  EXPECT_TRUE(std::regex_search(unit, std::regex("\nAmbientCapabilities=.*CAP_IPC_LOCK")));
  EXPECT_TRUE(std::regex_search(unit, std::regex("\nType=notify\n")));
  EXPECT_TRUE(std::regex_search(unit, std::regex("\nWatchdogSec=[1-9]")));
  EXPECT_TRUE(std::regex_search(unit, std::regex("\nRestrictAddressFamilies=.*AF_CAN")));
  EXPECT_FALSE(std::regex_search(unit, std::regex("\nPrivateDevices=(yes|true)"))) << "would hide /dev/i2c-*";
}

}  // namespace
