// check_system(): on this machine (a missing I2C bus, the real kernel facts) and on a fake
// /proc + /sys tree that stands for a tuned Raspberry Pi.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "host_probe.hpp"
#include "insd/system/system_check.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using insd::config::ServiceConfig;
using insd::config::SourceConfig;
using insd::sys::Finding;
using insd::sys::Severity;

SourceConfig source(std::string plugin, toml::table options, bool required = true) {
  SourceConfig s;
  s.plugin = plugin;
  s.name = plugin + "0";
  s.options = std::move(options);
  s.required = required;
  return s;
}

ServiceConfig config_with(std::vector<SourceConfig> sources) {
  ServiceConfig c;
  c.path = "test.toml";
  c.sources = std::move(sources);
  return c;
}

bool has(const insd::sys::SystemCheck& check, Severity severity, const std::string& topic, const std::string& text) {
  return std::any_of(check.findings.begin(), check.findings.end(), [&](const Finding& f) {
    return f.severity == severity && f.topic == topic && f.text.find(text) != std::string::npos;
  });
}

// A fake board: /proc and /sys files under a scratch folder.
class FakeBoard : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("insd-board-" + std::to_string(getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    host_.proc_root = (root_ / "proc").string();
    host_.sys_root = (root_ / "sys").string();
    host_.kernel_version = "6.6.31-rt31-v8+ #1 SMP PREEMPT_RT Raspbian";
    write("sys/kernel/realtime", "1");
    write("sys/devices/system/cpu/online", "0-3");
    write("sys/devices/system/cpu/isolated", "3");
    write("sys/devices/system/cpu/nohz_full", "3");
    write("sys/devices/system/cpu/cpu3/cpufreq/scaling_governor", "performance");
    write("sys/devices/system/clocksource/clocksource0/current_clocksource", "arch_sys_counter");
    write("sys/devices/system/clocksource/clocksource0/available_clocksource", "arch_sys_counter");
    write("proc/sys/kernel/sched_rt_runtime_us", "950000");
    write("proc/sys/kernel/sched_rt_period_us", "1000000");
    write("proc/self/status", "Name:\tinsd\nCapEff:\t0000000000804000\n");  // CAP_SYS_NICE, CAP_IPC_LOCK
    write("proc/self/cgroup", "0::/system.slice/insd.service\n");
    config_.runtime.cpu = 3;
  }
  void TearDown() override { fs::remove_all(root_); }

  void write(const std::string& relative, const std::string& text) {
    const fs::path file = root_ / relative;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text << "\n";
  }
  void can_interface(const std::string& name, int type, const std::string& state, const std::string& flags) {
    write("sys/class/net/" + name + "/type", std::to_string(type));
    write("sys/class/net/" + name + "/operstate", state);
    write("sys/class/net/" + name + "/flags", flags);
  }

  fs::path root_;
  insd::sys::HostPaths host_;
  ServiceConfig config_;
};

TEST(SystemCheck, MissingI2cBusCannotRunAndIsNamed) {
  ASSERT_FALSE(fs::exists("/dev/i2c-7")) << "this test needs a machine without /dev/i2c-7";
  const auto check = insd::sys::check_system(config_with({source("imu_i2c", toml::table{{"bus", "/dev/i2c-7"}})}));
  EXPECT_FALSE(check.can_run);
  EXPECT_TRUE(has(check, Severity::kFailure, "device", "/dev/i2c-7 does not exist"));
  EXPECT_NE(check.report.find("/dev/i2c-7"), std::string::npos);
  EXPECT_NE(check.report.find("CANNOT run"), std::string::npos);
}

TEST(SystemCheck, ReportNamesThisKernelsPreemptionModelAndClockSource) {
  const auto check = insd::sys::check_system(config_with({}));
  EXPECT_NE(check.report.find("preemption model"), std::string::npos);
  std::ifstream clock_file("/sys/devices/system/clocksource/clocksource0/current_clocksource");
  std::string clock;
  if (clock_file >> clock) {
    EXPECT_NE(check.report.find("clock source " + clock), std::string::npos) << check.report;
  }
}

TEST(SystemCheck, AccessibleSerialDeviceCanRun) {
  // /dev/null stands for the GPS UART: a character device everyone may read and write.
  const auto check = insd::sys::check_system(config_with({source("gps_nmea", toml::table{{"device", "/dev/null"}})}));
  EXPECT_TRUE(has(check, Severity::kOk, "device", "device /dev/null present and accessible"));
  EXPECT_TRUE(check.can_run) << check.report;
}

TEST(SystemCheck, ARegularFileIsNotTakenForADevice) {
  const fs::path file = fs::temp_directory_path() / ("insd-not-a-tty-" + std::to_string(getpid()));
  std::ofstream(file) << "plain file\n";
  const auto check = insd::sys::check_system(config_with({source("gps_nmea", toml::table{{"device", file.string()}})}));
  fs::remove(file);
  EXPECT_TRUE(has(check, Severity::kWarning, "device", "not a character device")) << check.report;
}

TEST(SystemCheck, MissingDeviceOfOptionalSourceIsOnlyAWarning) {
  const auto check = insd::sys::check_system(
      config_with({source("gps_nmea", toml::table{{"device", "/dev/ttyAMA9-absent"}}, /*required=*/false)}));
  EXPECT_TRUE(has(check, Severity::kWarning, "device", "/dev/ttyAMA9-absent does not exist"));
  EXPECT_TRUE(check.can_run);
}

TEST_F(FakeBoard, TunedBoardHasNoWarnings) {
  config_.sources = {source("imu_can", toml::table{{"transport", "socketcan"}, {"interface", "can0"}})};
  can_interface("can0", 280, "up", "0x40c1");
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_TRUE(check.can_run) << check.report;
  EXPECT_TRUE(has(check, Severity::kOk, "kernel", "preemption model PREEMPT_RT"));
  EXPECT_TRUE(has(check, Severity::kOk, "cpu", "estimator CPU 3 is isolated and nohz_full"));
  EXPECT_TRUE(has(check, Severity::kOk, "cpu", "governor performance"));
  EXPECT_TRUE(has(check, Severity::kOk, "clock", "clock source arch_sys_counter"));
  EXPECT_TRUE(has(check, Severity::kOk, "device", "interface can0 present and up"));
  EXPECT_TRUE(has(check, Severity::kOk, "memory", "mlockall possible"));
  for (const auto& f : check.findings) {
    if (f.topic != "realtime") {
      EXPECT_NE(f.severity, Severity::kWarning) << f.text;
    }
  }
}

TEST_F(FakeBoard, NonRtKernelOndemandGovernorAndUnisolatedCpuAreWarnings) {
  fs::remove(root_ / "sys/kernel/realtime");
  host_.kernel_version = "6.1.0-21-arm64 #1 SMP PREEMPT_DYNAMIC Debian 6.1.90-1";
  write("sys/devices/system/cpu/isolated", "");
  write("sys/devices/system/cpu/cpu3/cpufreq/scaling_governor", "ondemand");
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_TRUE(has(check, Severity::kWarning, "kernel", "preemption model PREEMPT_DYNAMIC, not PREEMPT_RT"));
  EXPECT_TRUE(has(check, Severity::kWarning, "cpu", "CPU 3 is not isolated: add isolcpus=3"));
  EXPECT_TRUE(has(check, Severity::kWarning, "cpu", "governor ondemand"));
  EXPECT_TRUE(check.can_run) << "tuning warnings must not stop the service";
}

TEST_F(FakeBoard, NoRtBudgetIsAWarningNotAFailure) {
  write("proc/sys/kernel/sched_rt_runtime_us", "0");
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_TRUE(has(check, Severity::kWarning, "realtime", "sched_rt_runtime_us = 0"));
  EXPECT_TRUE(check.can_run);
}

TEST_F(FakeBoard, CgroupV1WithoutRtBudgetIsExplained) {
  write("proc/self/cgroup", "4:cpu,cpuacct:/system.slice/insd.service\n1:name=systemd:/system.slice/insd.service\n");
  write("sys/fs/cgroup/cpu,cpuacct/system.slice/insd.service/cpu.rt_runtime_us", "0");
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_TRUE(has(check, Severity::kWarning, "realtime", "CONFIG_RT_GROUP_SCHED")) << check.report;
  EXPECT_TRUE(has(check, Severity::kWarning, "realtime", "/system.slice/insd.service"));
}

TEST_F(FakeBoard, MissingCanInterfaceCannotRun) {
  config_.sources = {source("imu_can", toml::table{{"transport", "socketcan"}, {"interface", "can1"}})};
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_FALSE(check.can_run);
  EXPECT_TRUE(has(check, Severity::kFailure, "device", "interface can1 does not exist"));
}

TEST_F(FakeBoard, NonCanInterfaceCannotRun) {
  config_.sources = {source("imu_can", toml::table{{"interface", "eth0"}})};
  can_interface("eth0", 1, "up", "0x1003");
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_FALSE(check.can_run);
  EXPECT_TRUE(has(check, Severity::kFailure, "device", "eth0 is not a CAN interface"));
}

TEST_F(FakeBoard, DownCanInterfaceIsAWarningWithTheCommandToRaiseIt) {
  config_.sources = {source("imu_can", toml::table{{"interface", "can0"}})};
  can_interface("can0", 280, "down", "0x80");
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_TRUE(check.can_run);
  EXPECT_TRUE(has(check, Severity::kWarning, "device", "ip link set can0 up type can bitrate 500000"));
}

TEST_F(FakeBoard, ReplayedCanLogNeedsNoInterface) {
  config_.sources = {source("imu_can", toml::table{{"transport", "candump"}, {"interface", "can0"}})};
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_TRUE(check.can_run) << check.report;
  EXPECT_TRUE(has(check, Severity::kInfo, "device", "no source uses"));
}

// ctest sets INSD_TEST_EXEC_WRAPPER exactly when this test itself runs under qemu-user.
TEST(SystemCheck, SaysWhenItRunsUnderUserModeEmulation) {
  const bool emulated = !insd::deploy_test::env_or_empty("INSD_TEST_EXEC_WRAPPER").empty();
  const auto check = insd::sys::check_system(config_with({}));
  EXPECT_EQ(has(check, Severity::kInfo, "realtime", "running under user-mode emulation"), emulated) << check.report;
  EXPECT_EQ(insd::sys::detail::user_mode_emulator("/proc").has_value(), emulated);
}

// The default priority 80 is tried for real: granted or refused, the trial answers (a SCHED_FIFO
// thread that stalls, as under a mismatched qemu loader, would be a warning, not a hang).
TEST(SystemCheck, RealtimeTrialAnswersGrantedOrRefused) {
  ServiceConfig config = config_with({});
  config.runtime.priority = 80;
  const auto check = insd::sys::check_system(config);
  const bool granted = has(check, Severity::kOk, "realtime", "SCHED_FIFO at priority 80 obtained");
  const bool refused = has(check, Severity::kWarning, "realtime", "SCHED_FIFO at priority 80 refused");
  EXPECT_TRUE(granted != refused) << check.report;
}

TEST_F(FakeBoard, EmulatedProcessIsToldItsFindingsAreTheHosts) {
  fs::create_directories(root_ / "proc/thread-self");
  fs::create_symlink("/usr/bin/insd", root_ / "proc/self/exe");
  fs::create_symlink("/usr/bin/qemu-aarch64", root_ / "proc/thread-self/exe");
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_TRUE(has(check, Severity::kInfo, "realtime", "user-mode emulation (/usr/bin/qemu-aarch64)")) << check.report;
  EXPECT_TRUE(check.can_run);
}

TEST_F(FakeBoard, NativeProcessIsNotTakenForEmulated) {
  fs::create_directories(root_ / "proc/thread-self");
  fs::create_symlink("/usr/bin/insd", root_ / "proc/self/exe");
  fs::create_symlink("/usr/bin/insd", root_ / "proc/thread-self/exe");
  EXPECT_FALSE(insd::sys::detail::user_mode_emulator(host_.proc_root));
  const auto check = insd::sys::check_system(config_, host_);
  EXPECT_FALSE(has(check, Severity::kInfo, "realtime", "user-mode emulation")) << check.report;
}

TEST(CpuList, ParsesRangesAndSingles) {
  const auto cpus = insd::sys::detail::parse_cpu_list("0-2,5\n");
  ASSERT_TRUE(cpus);
  EXPECT_EQ(*cpus, (std::set<int>{0, 1, 2, 5}));
  EXPECT_EQ(insd::sys::detail::parse_cpu_list(""), std::set<int>{});
  EXPECT_FALSE(insd::sys::detail::parse_cpu_list("3-1"));
  EXPECT_FALSE(insd::sys::detail::parse_cpu_list("a"));
}

TEST(PreemptionModel, TellsTheKernelFlavoursApart) {
  using insd::sys::detail::preemption_model;
  EXPECT_EQ(preemption_model("#1 SMP PREEMPT_RT Debian", std::nullopt), "PREEMPT_RT");
  EXPECT_EQ(preemption_model("#1 SMP Debian", std::string("1")), "PREEMPT_RT");
  EXPECT_EQ(preemption_model("#1 SMP PREEMPT_DYNAMIC Debian", std::nullopt), "PREEMPT_DYNAMIC");
  EXPECT_EQ(preemption_model("#1 SMP PREEMPT Debian", std::nullopt), "PREEMPT");
  EXPECT_EQ(preemption_model("#1 SMP Debian 6.1", std::string("0")), "none/voluntary");
}

}  // namespace
