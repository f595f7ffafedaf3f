// The insd binary as a user runs it: the default configuration, the documented flags and exit
// codes, clean shutdown on a signal, and deterministic lockstep runs of the simulated robot.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>

#include "run_process.hpp"

using insd::test::insd_binary;
using insd::test::run_process;
using insd::test::source_dir;

namespace {

std::string default_config() { return source_dir() + "/config/default.toml"; }

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  chmod(path.c_str(), 0644);  // whatever the umask: insd refuses a config others could write
  return path;
}

// The default configuration with the simulator as fast as possible: a deterministic drive.
std::string lockstep_config(double duration_s) {
  std::ifstream in(default_config());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex speed(R"(\nspeed\s*=\s*[^\n]*)");
  const std::regex duration(R"(\nduration_s\s*=\s*[^\n]*)");
  text = std::regex_replace(text, speed, "");
  text = std::regex_replace(text, duration, "");
  // Files the default names relative to its own folder, for a copy that lives elsewhere.
  const std::regex cyclone(R"re(cyclone_config\s*=\s*"([^"/]+)")re");
  text = std::regex_replace(text, cyclone, "cyclone_config = \"" + source_dir() + "/config/$1\"");
  const auto at = text.find("plugin = \"sim\"");
  text.insert(at + std::string("plugin = \"sim\"").size(),
              "\nspeed = \"max\"\nduration_s = " + std::to_string(duration_s));
  return write_temp("lockstep_" + std::to_string(static_cast<int>(duration_s)) + ".toml", text);
}

double summary_value(const std::string& out, const std::string& key) {
  const std::regex re("summary:.*" + key + "=([0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(out, m, re)) return -1.0;
  return std::stod(m[1]);
}

}  // namespace

TEST(Cli, VersionAndHelpExitZero) {
  auto r = run_process({insd_binary(), "--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("insd "), std::string::npos);
  r = run_process({insd_binary(), "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--check-config"), std::string::npos);
}

TEST(Cli, UnknownArgumentIsAUsageError) {
  const auto r = run_process({insd_binary(), "--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown argument '--frobnicate'"), std::string::npos);
}

TEST(Cli, CheckConfigAcceptsTheDefault) {
  const auto r = run_process({insd_binary(), "--check-config", default_config()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("valid"), std::string::npos);
}

TEST(Cli, CheckConfigNamesFileLineAndKeyOfAMistake) {
  const std::string path = write_temp("typo.toml", "[runtime]\nrate_hz = 100\npriorty = 80\n[[source]]\nplugin = \"sim\"\n");
  const auto r = run_process({insd_binary(), "--check-config", path});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find(path + ":3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("priorty"), std::string::npos);
  EXPECT_NE(r.output.find("priority"), std::string::npos);  // the closest valid key
}

TEST(Cli, AConfigOthersCouldWriteIsRefusedWithTheFix) {
  const std::string path = write_temp("group_writable.toml", "[[source]]\nplugin = \"sim\"\n");
  chmod(path.c_str(), 0664);
  // A group that is not the owner's private one (nogroup); a user's own private group is allowed.
  if (chown(path.c_str(), static_cast<uid_t>(-1), 65534) != 0) GTEST_SKIP() << "cannot chgrp to nogroup here";
  const auto r = run_process({insd_binary(), "--check-config", path});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(path), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("chmod go-w"), std::string::npos) << r.output;
}

TEST(Cli, AnUnsafeConfigIsAcceptedOnlyWhenExplicitlyAllowed) {
  const std::string path = write_temp("world_writable.toml", "[[source]]\nplugin = \"sim\"\n");
  chmod(path.c_str(), 0666);
  EXPECT_EQ(run_process({insd_binary(), "--check-config", path}).exit_code, 3);
  const auto flag = run_process({insd_binary(), "--check-config", path, "--allow-unsafe-config"});
  EXPECT_EQ(flag.exit_code, 0) << flag.output;
  setenv("INSD_ALLOW_UNSAFE_CONFIG", "1", 1);
  const auto env = run_process({insd_binary(), "--check-config", path});
  unsetenv("INSD_ALLOW_UNSAFE_CONFIG");
  EXPECT_EQ(env.exit_code, 0) << env.output;
}

TEST(Cli, MissingPluginSaysWhereItLooked) {
  const std::string path = write_temp("missing.toml", "[[source]]\nplugin = \"no_such_source\"\n");
  const auto r = run_process({insd_binary(), "--check-config", path});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("no_such_source"), std::string::npos);
  EXPECT_NE(r.output.find("searched"), std::string::npos) << r.output;
}

TEST(Cli, ListAndDescribePlugins) {
  auto r = run_process({insd_binary(), "--list-plugins"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"sim", "complementary", "console"}) EXPECT_NE(r.output.find(name), std::string::npos) << name;
  r = run_process({insd_binary(), "--describe", "sim"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("rate_hz"), std::string::npos) << r.output;
  r = run_process({insd_binary(), "--describe", "runtime"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("priority"), std::string::npos);
}

TEST(Cli, DefaultConfigRunsAndPrintsStatusLines) {
  const auto r = run_process({insd_binary(), "--config", default_config(), "--duration", "5"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(r.seconds, 5.0 + 4.0 * insd::test::time_scale());  // the 5 s run, start-up and shut-down
  // One status line a second, with the attitude and its error against the simulator's truth.
  const std::regex status(R"(rpy_deg=[-0-9.]+,[-0-9.]+,[-0-9.]+ .*att_err_deg=[-0-9.]+)");
  const auto lines = std::distance(std::sregex_iterator(r.output.begin(), r.output.end(), status), std::sregex_iterator());
  EXPECT_GE(lines, 3) << r.output;
}

TEST(Cli, SigintStopsWithinOneSecondAndExitsZero) {
  // Signalled once running (start-up takes longer under emulation: time_scale()).
  const auto r = run_process({insd_binary(), "--config", default_config()}, 2.0 * insd::test::time_scale());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(r.seconds_after_signal, 1.0 * insd::test::time_scale());
}

// The signals are insd's main's, not the Service's: SIGHUP re-reads the file and swaps the
// estimators without stopping (the run goes on to a clean SIGINT), SIGTERM stops like SIGINT.
TEST(Cli, SighupReloadsAndTheRunGoesOnToACleanStop) {
  const double scale = insd::test::time_scale();
  const auto r = insd::test::run_process({insd_binary(), "--config", default_config()},
                                         {{2.0 * scale, SIGHUP}, {3.5 * scale, SIGTERM}});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("signal SIGHUP: re-reading"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("swapping at the next cycle"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("signal SIGTERM: stopping"), std::string::npos) << r.output;
  EXPECT_LT(r.seconds_after_signal, 1.0 * scale);
}

// The simulated 5-minute drive in lockstep: attitude error (heading included) after the first
// 5 s under 2 deg RMS, and two runs agree to the last digit.
TEST(Cli, LockstepDriveIsAccurateAndDeterministic) {
  const std::string cfg = lockstep_config(300.0);
  const auto a = run_process({insd_binary(), "--config", cfg});
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const double rms = summary_value(a.output, "attitude_rms_deg");
  ASSERT_GE(rms, 0.0) << a.output;
  EXPECT_LT(rms, 2.0);
  const auto b = run_process({insd_binary(), "--config", cfg});
  ASSERT_EQ(b.exit_code, 0);
  EXPECT_EQ(summary_value(b.output, "attitude_rms_deg"), rms);
  EXPECT_EQ(summary_value(b.output, "heading_rms_deg"), summary_value(a.output, "heading_rms_deg"));
}
