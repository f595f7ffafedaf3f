// The whole service: `insd` with the simulated robot, the complementary filter and the dds sink,
// and insd-echo in another process receiving what it publishes. Skipped when insd is not built.
#include <csignal>
#include <filesystem>
#include <fstream>

#include "dds_test_support.hpp"

namespace {

using namespace insd::dds::test;
using namespace std::chrono_literals;

TEST(DdsEndToEnd, InsdWithSimAndDdsSinkPublishesToAnotherProcess) {
  const std::string insd = env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/insd";
  if (!std::filesystem::exists(insd)) GTEST_SKIP() << insd << " is not built";
  const std::string ns = unique_namespace("e2e");
  const std::string config = "/tmp/insd_dds_e2e_" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream out(config);
    out << service_config_text(ns);
  }
  auto echo = spawn_echo({"--namespace", ns, "--topic", "imu", "--topic", "odom", "--topic", "nav_state", "--topic",
                          "diagnostics", "--json", "--count", "3", "--timeout", "40"});
  auto service = spawn_process({insd, "--config", config, "--duration", "45"});
  echo->wait_for(45s);
  kill(service->pid, SIGINT);
  service->wait_for(10s);
  std::remove(config.c_str());
  ASSERT_TRUE(echo->succeeded()) << "insd-echo did not get 3 samples of imu, odom, nav_state and diagnostics; insd "
                                 << (service->exited ? "exited with status " + std::to_string(service->status)
                                                     : std::string("was still running"));
  // The simulated robot rests for its first 10 s: FLU specific force is +g on z.
  int imu_lines = 0;
  for (const auto& line : echo->lines()) {
    if (json_topic(line) != "rt/" + ns + "/imu") continue;
    std::size_t at = 0;
    number_after(line, "\"linear_acceleration\":{", 0, &at);
    ++imu_lines;
    EXPECT_NEAR(number_after(line, "\"z\":", at), 9.77, 0.5) << line;
  }
  EXPECT_GE(imu_lines, 3);
}

}  // namespace
