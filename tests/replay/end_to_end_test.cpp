// End-to-end through the real service: bin/insd with replay -> complementary -> recorder, and
// bin/insd-eval on the result. Skipped (with the reason) when those binaries are not built.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "../eval/temp_dir.hpp"
#include "insd/asl/asl_streams.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd {
namespace {

using test::read_text;
using test::TempDir;

std::filesystem::path bin_dir() {
  const char* d = std::getenv("INSD_BIN_DIR");
  return d != nullptr ? std::filesystem::path(d) : std::filesystem::path();
}

// Why the end-to-end tests cannot run here, or "".
std::string missing() {
  const std::filesystem::path b = bin_dir();
  if (b.empty()) return "INSD_BIN_DIR is not set";
  for (const char* tool : {"insd", "insd-eval"}) {
    if (!std::filesystem::exists(b / tool)) return (b / tool).string() + " is not built";
  }
  const char* plugins = std::getenv("INSD_PLUGIN_PATH");
  if (plugins == nullptr || !std::filesystem::exists(std::filesystem::path(plugins) / "libinsd_complementary.so"))
    return "the complementary estimator plugin is not built";
  return "";
}

// A program of this build as a shell word, behind the emulator of a cross build's tests
// (INSD_TEST_EXEC_WRAPPER, e.g. "qemu-aarch64 -L /") when there is one.
std::string program(const char* name) {
  const char* wrapper = std::getenv("INSD_TEST_EXEC_WRAPPER");
  return (wrapper != nullptr ? std::string(wrapper) + " " : std::string()) + "'" + (bin_dir() / name).string() + "'";
}

// Runs `command`, output to `log`; returns its exit status.
int run(const std::string& command, const std::filesystem::path& log) {
  const int rc = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A config: replay `data` to stop_s at speed "max" -> complementary -> recorder into `out`.
std::filesystem::path write_config(const TempDir& dir, const std::string& name, const std::filesystem::path& data,
                                   const std::filesystem::path& out, double stop_s) {
  return dir.write(name + ".toml", "[runtime]\nrate_hz = 100\nlock_memory = false\n\n"
                                   "[[source]]\nplugin = \"replay\"\npath = \"" + data.string() +
                                       "\"\nspeed = \"max\"\nstop_s = " + std::to_string(stop_s) + "\n\n"
                                       "[estimator]\nprimary = \"complementary\"\n\n"
                                       "[[sink]]\nplugin = \"recorder\"\npath = \"" + out.string() + "\"\n");
}

int run_insd(const TempDir& dir, const std::string& name, const std::filesystem::path& data,
             const std::filesystem::path& out, double stop_s = 15.0) {
  const std::filesystem::path cfg = write_config(dir, name, data, out, stop_s);
  const std::filesystem::path log = dir.path() / (name + ".log");
  const int rc = run(program("insd") + " --config '" + cfg.string() + "'", log);
  EXPECT_EQ(rc, 0) << read_text(log);
  return rc;
}

const std::filesystem::path kBroad02 = test::data_dir() / "broad" / "02_undisturbed_slow_rotation_B";

TEST(EndToEnd, TwoMaxSpeedReplaysGiveIdenticalRecordings) {
  if (const std::string why = missing(); !why.empty()) GTEST_SKIP() << why;
  TempDir dir;
  ASSERT_EQ(run_insd(dir, "a", kBroad02, dir.path() / "a"), 0);
  ASSERT_EQ(run_insd(dir, "b", kBroad02, dir.path() / "b"), 0);
  const std::string a = read_text(dir.path() / "a" / "nav0" / "data.csv");
  const std::string b = read_text(dir.path() / "b" / "nav0" / "data.csv");
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 1000);
  EXPECT_TRUE(a == b) << "nav0/data.csv differs between two lockstep runs";
  EXPECT_TRUE(read_text(dir.path() / "a" / "imu0" / "data.csv") == read_text(dir.path() / "b" / "imu0" / "data.csv"));
}

TEST(EndToEnd, ReplayingARecordingGivesTheSameNavigationOutput) {
  if (const std::string why = missing(); !why.empty()) GTEST_SKIP() << why;
  TempDir dir;
  ASSERT_EQ(run_insd(dir, "live", kBroad02, dir.path() / "live"), 0);
  // The first run's recording is a data set in its own right: replay it through the same chain.
  ASSERT_EQ(run_insd(dir, "again", dir.path() / "live", dir.path() / "again"), 0);
  const std::string a = read_text(dir.path() / "live" / "nav0" / "data.csv");
  const std::string b = read_text(dir.path() / "again" / "nav0" / "data.csv");
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 1000);
  EXPECT_TRUE(a == b) << "the replayed recording gives another navigation output";
}

TEST(EndToEnd, InsdEvalScoresARecordingAndRejectsAnEnuReferencedOne) {
  if (const std::string why = missing(); !why.empty()) GTEST_SKIP() << why;
  TempDir dir;
  // Trial 02 starts with ~40 s at rest (not scored): run into its moving part.
  ASSERT_EQ(run_insd(dir, "run", kBroad02, dir.path() / "run", 55.0), 0);
  const std::string eval = program("insd-eval") + " --truth '" + kBroad02.string() + "' --json";
  const std::filesystem::path log = dir.path() / "eval.json";
  ASSERT_EQ(run(eval + " --estimate '" + (dir.path() / "run").string() + "'", log), 0) << read_text(log);
  const std::string json = read_text(log);
  EXPECT_NE(json.find("\"total_rmse_deg\": "), std::string::npos) << json;
  EXPECT_EQ(json.find("\"total_rmse_deg\": null"), std::string::npos) << json;

  // A recording whose quaternions are body -> ENU (the truth itself, unconverted) is refused.
  const asl::TruthTable truth = asl::read_truth(kBroad02);
  std::filesystem::create_directories(dir.path() / "enu" / "nav0");
  std::ofstream nav(dir.path() / "enu" / "nav0" / "data.csv");
  nav.precision(17);
  nav << "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n";
  for (const asl::TruthRow& r : truth.rows) {
    if (std::isfinite(r.q[0])) nav << r.t_ns << ',' << r.q[0] << ',' << r.q[1] << ',' << r.q[2] << ',' << r.q[3] << '\n';
  }
  nav.close();
  const std::filesystem::path log2 = dir.path() / "eval2.txt";
  EXPECT_EQ(run(eval + " --estimate '" + (dir.path() / "enu").string() + "'", log2), 2) << read_text(log2);
  EXPECT_NE(read_text(log2).find("frame mismatch"), std::string::npos) << read_text(log2);
}

}  // namespace
}  // namespace insd
