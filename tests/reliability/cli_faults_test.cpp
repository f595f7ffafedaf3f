// The insd binary with misbehaving plugins: a required source that fails stops it with a
// message and a non-zero exit; a sink blocked for ever does not keep a stop signal (SIGINT and
// SIGTERM take the same path) from ending it.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>

#include "fault_config.hpp"
#include "run_process.hpp"

using insd::test::imu_fault_source;
using insd::test::insd_binary;
using insd::test::kRealTimeForEver;
using insd::test::run_process;

namespace {

std::string write_config(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << "[runtime]\nplugin_path = [\"" RELIABILITY_PLUGIN_DIR "\"]\nlock_memory = false\n" << body;
  chmod(path.c_str(), 0644);  // insd refuses a config others could have written
  return path;
}

}  // namespace

TEST(CliFaults, ARequiredSourceThatFailsStopsInsdWithAMessageAndExitOne) {
  const std::string path =
      write_config("required.toml", imu_fault_source("fast = false\nfault = \"error_at_start\"\n"));
  const auto r = run_process({insd_binary(), "--config", path, "--duration", "20"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("fault_source"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot open /dev/imaginary"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("required"), std::string::npos) << r.output;
  EXPECT_LT(r.seconds, 15.0);
}

TEST(CliFaults, AStopSignalEndsInsdWithinABoundWhileASinkIsBlockedForEver) {
  const std::string path = write_config("blocked.toml", imu_fault_source(kRealTimeForEver) + R"(
[[sink]]
plugin = "blocking_sink"
)");
  const auto r = run_process({insd_binary(), "--config", path}, 1.5);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GE(r.seconds_after_signal, 0.0);
  EXPECT_LT(r.seconds_after_signal, 10.0) << r.output;
  EXPECT_NE(r.output.find("abandoning its thread"), std::string::npos) << r.output;
}
