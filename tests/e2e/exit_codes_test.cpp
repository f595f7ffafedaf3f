// Every exit code the README and `insd --help` document, through the binary (issue 16):
//   0 ok; 1 a required plugin failed while running; 2 bad command line; 3 invalid config, or a
//   plugin not on the search path (named in a config or by --describe); 4 a plugin that is there
//   but refused (ABI mismatch, unsafe file, dlopen error), or that could not be configured;
//   5 --check-system: this machine cannot run the configured set-up.
// The misbehaving plugins are the test plugins of tests/loader (abi_mismatch) and
// tests/reliability (fault_source, steady_est); the configure failure is the real recorder's.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include "run_process.hpp"

using insd::test::insd_binary;
using insd::test::ProcessResult;
using insd::test::run_process;

namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/exit_codes_" + name; }

// A config searching `plugin_dir` first (no real-time memory locking), then `body`.
std::string write_config(const std::string& name, const std::string& plugin_dir, const std::string& body) {
  const std::string path = temp_path(name);
  std::ofstream(path) << "[runtime]\nplugin_path = [\"" << plugin_dir << "\"]\nlock_memory = false\n" << body;
  chmod(path.c_str(), 0644);  // insd refuses a config others could have written
  return path;
}

// fault_source as a steady IMU that never ends (a `fault = ...` line may follow), and the steady
// estimator; together they run until stopped.
const std::string kSource = "[[source]]\nplugin = \"fault_source\"\nname = \"imu\"\nsamples = 0\nfast = false\n";
const std::string kEstimator = "\n[estimator]\nprimary = \"steady_est\"\n";
const std::string kSteady = kSource + kEstimator;

// The abi_mismatch test plugin as the only source.
constexpr const char* kAbiMismatch = R"(
[[source]]
plugin = "abi_mismatch"
)";

// Runs insd with INSD_PLUGIN_PATH set to `plugin_path` for the child (restored after).
ProcessResult run_with_plugin_path(const std::vector<std::string>& argv, const std::string& plugin_path) {
  const char* before = std::getenv("INSD_PLUGIN_PATH");
  const std::optional<std::string> saved = before ? std::optional<std::string>(before) : std::nullopt;
  setenv("INSD_PLUGIN_PATH", plugin_path.c_str(), 1);
  ProcessResult r = run_process(argv);
  if (saved) setenv("INSD_PLUGIN_PATH", saved->c_str(), 1);
  else unsetenv("INSD_PLUGIN_PATH");
  return r;
}

bool has(const ProcessResult& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

}  // namespace

TEST(ExitCodes, ZeroWhenARunEndsAsAskedAndForTheInformationalCommands) {
  const std::string cfg = write_config("ok.toml", RELIABILITY_PLUGIN_DIR, kSteady);
  const auto run = run_process({insd_binary(), "--config", cfg, "--duration", "1"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const auto check = run_process({insd_binary(), "--check-config", cfg});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_TRUE(has(check, "valid")) << check.output;
  for (const char* flag : {"--version", "--help", "--list-plugins"}) {
    const auto r = run_process({insd_binary(), flag});
    EXPECT_EQ(r.exit_code, 0) << flag << "\n" << r.output;
  }
  const auto describe = run_with_plugin_path({insd_binary(), "--describe", "fault_source"}, RELIABILITY_PLUGIN_DIR);
  EXPECT_EQ(describe.exit_code, 0) << describe.output;
  EXPECT_TRUE(has(describe, "fault_at")) << describe.output;
}

TEST(ExitCodes, ZeroForEveryShippedConfig) {
  // What the README tells a user to run must validate: a renamed or retyped option (nhc became
  // auto|on|off) has to be carried into config/ too.
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(insd::test::source_dir() + "/config")) {
    if (entry.path().extension() != ".toml") continue;
    const auto r = run_process({insd_binary(), "--check-config", entry.path().string()});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.output;
    ++checked;
  }
  EXPECT_GE(checked, 5);  // default, sim-uav, pi-i2c, pi-can, secure-dds
}

TEST(ExitCodes, OneWhenARequiredSourceFailsWhileRunning) {
  // The source throws from run() (tests/reliability/cli_faults_test.cpp has one returning an error).
  const std::string cfg = write_config("run_fails.toml", RELIABILITY_PLUGIN_DIR,
                                       kSource + "fault = \"throw_at_start\"\n" + kEstimator);
  // It validates and starts: the failure is the running source's.
  EXPECT_EQ(run_process({insd_binary(), "--check-config", cfg}).exit_code, 0);
  const auto r = run_process({insd_binary(), "--config", cfg, "--duration", "20"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r, "the device exploded")) << r.output;
  EXPECT_LT(r.seconds, 15.0 * insd::test::time_scale()) << "it stopped by itself, not at --duration";
}

TEST(ExitCodes, TwoForABadCommandLine) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--frobnicate"}, {"--config"}, {"--duration", "abc", "--config", "x.toml"},
        {"--list-plugins", "--version"}, {"--check-config", "x.toml", "--duration", "5"}}) {
    std::vector<std::string> argv{insd_binary()};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << args.front() << "\n" << r.output;
    EXPECT_TRUE(has(r, "usage: insd")) << r.output;
  }
}

TEST(ExitCodes, ThreeForAnInvalidConfigAndForAPluginNotOnTheSearchPath) {
  const std::string typo = write_config("typo.toml", RELIABILITY_PLUGIN_DIR, kSource + "bogus_key = 1\n" + kEstimator);
  for (const char* action : {"--check-config", "--config", "--check-system"}) {
    const auto r = run_process({insd_binary(), action, typo});
    EXPECT_EQ(r.exit_code, 3) << action << "\n" << r.output;
    EXPECT_TRUE(has(r, "bogus_key")) << r.output;
  }
  const std::string missing = write_config("missing.toml", RELIABILITY_PLUGIN_DIR, "[[source]]\nplugin = \"no_such_source\"\n");
  for (const char* action : {"--check-config", "--config"}) {
    const auto r = run_process({insd_binary(), action, missing});
    EXPECT_EQ(r.exit_code, 3) << action << "\n" << r.output;
    EXPECT_TRUE(has(r, "plugin 'no_such_source' not found")) << r.output;
  }
  // --describe looks a name up on the same search path: not there is the same 3.
  const auto describe = run_process({insd_binary(), "--describe", "no_such_source"});
  EXPECT_EQ(describe.exit_code, 3) << describe.output;
  EXPECT_TRUE(has(describe, "searched")) << describe.output;
  // A file that does not exist is an invalid config too.
  EXPECT_EQ(run_process({insd_binary(), "--check-config", temp_path("absent.toml")}).exit_code, 3);
}

TEST(ExitCodes, FourForAPluginThatIsThereButRefusedToLoad) {
  const std::string cfg = write_config("abi.toml", INSD_TEST_PLUGIN_DIR, kAbiMismatch);
  for (const char* action : {"--check-config", "--config"}) {
    const auto r = run_process({insd_binary(), action, cfg});
    EXPECT_EQ(r.exit_code, 4) << action << "\n" << r.output;
    EXPECT_TRUE(has(r, "plugin ABI version 999")) << r.output;
  }
  const auto describe = run_with_plugin_path({insd_binary(), "--describe", "abi_mismatch"}, INSD_TEST_PLUGIN_DIR);
  EXPECT_EQ(describe.exit_code, 4) << describe.output;
  EXPECT_TRUE(has(describe, "plugin ABI version 999")) << describe.output;
  // A refused plugin beside a mistake in the file: still 4, the installation needs fixing too.
  const std::string both = write_config("abi_and_typo.toml", INSD_TEST_PLUGIN_DIR, std::string(kAbiMismatch) + "[estimator]\nprimry = \"x\"\n");
  const auto r = run_process({insd_binary(), "--check-config", both});
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(has(r, "primry")) << r.output;
}

TEST(ExitCodes, FourForAPluginFileThatIsUnsafeOrNotALibrary) {
  const std::string dir = temp_path("plugins");
  std::filesystem::create_directories(dir);
  // A world-writable copy of a good plugin: refused before dlopen.
  const std::string copy = dir + "/libinsd_fault_source.so";
  std::filesystem::copy_file(RELIABILITY_PLUGIN_DIR "/libinsd_fault_source.so", copy,
                             std::filesystem::copy_options::overwrite_existing);
  chmod(copy.c_str(), 0666);
  const auto unsafe = run_process({insd_binary(), "--check-config", write_config("unsafe.toml", dir, kSteady)});
  EXPECT_EQ(unsafe.exit_code, 4) << unsafe.output;
  EXPECT_TRUE(has(unsafe, "world-writable")) << unsafe.output;
  // A file with a plugin's name that is no shared library: dlopen refuses it.
  const std::string garbage = dir + "/libinsd_not_elf.so";
  std::ofstream(garbage) << "not a shared library\n";
  chmod(garbage.c_str(), 0644);
  const auto dl = run_process({insd_binary(), "--check-config",
                               write_config("not_elf.toml", dir, "[[source]]\nplugin = \"not_elf\"\n")});
  EXPECT_EQ(dl.exit_code, 4) << dl.output;
  EXPECT_TRUE(has(dl, "plugin 'not_elf': cannot load")) << dl.output;
}

TEST(ExitCodes, FourForAPluginThatCannotBeConfigured) {
  // The recorder with an empty folder: the config validates, the sink's configure() refuses it.
  const std::string cfg = write_config("configure_fails.toml", RELIABILITY_PLUGIN_DIR,
                                       kSteady + "\n[[sink]]\nplugin = \"recorder\"\npath = \"\"\n");
  EXPECT_EQ(run_process({insd_binary(), "--check-config", cfg}).exit_code, 0);
  const auto r = run_process({insd_binary(), "--config", cfg, "--duration", "5"});
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(has(r, "option 'path' (the output folder) is required")) << r.output;
}

TEST(ExitCodes, FiveWhenCheckSystemFindsTheMachineCannotRunIt) {
  const std::string device = temp_path("no_such_i2c_bus");
  const std::string cfg = write_config("system.toml", RELIABILITY_PLUGIN_DIR,
                                       "[[source]]\nplugin = \"imu_i2c\"\nbus = \"" + device +
                                           "\"\ndevices = [{ chip = \"itg3200\", address = 0x68, role = \"gyro\" }]\n");
  ASSERT_EQ(run_process({insd_binary(), "--check-config", cfg}).exit_code, 0) << "the config itself is valid";
  const auto r = run_process({insd_binary(), "--check-system", cfg});
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_TRUE(has(r, device + " does not exist")) << r.output;
  EXPECT_TRUE(has(r, "this machine cannot run the configured set-up")) << r.output;
}
