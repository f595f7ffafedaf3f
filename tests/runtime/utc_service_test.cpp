// The published UTC, through the service (in-process, real plugins, lockstep): one owner (the
// estimator stage, core/utc_mapping.hpp) maps every NavState's t_ns to UTC from the latest GNSS
// fix's epoch, t_ns - the latency its source declares.
//   - The simulator stamps each epoch itself (latency 0) and knows the true UTC of every sample:
//     start_utc + the sample's simulated time (plugins/sim/src/utc.cpp). Published UTC = truth.
//   - A replayed receiver whose fixes arrive 50 ms after their epoch (the NaveGo drive: NMEA time
//     12:00:00.000 of t = 0 is received at 0.05 s) is as true once its dataset.toml declares
//     gnss_latency_s = 0.05, and exactly that late when it declares nothing (-1: unknown).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../eval/temp_dir.hpp"
#include "../reliability/service_harness.hpp"
#include "insd/sim/utc.hpp"

using namespace insd;

namespace {

constexpr std::int64_t kMs = 1'000'000;

using test::RunResult;
using test::run_service;

// Worst |published UTC - true UTC| over the estimates published after the first dated fix, each
// of which must say its UTC is GNSS time. true_utc(t_ns) is the truth of the sample at t_ns.
template <class TrueUtc>
std::int64_t worst_utc_error_ns(const RunResult& r, TrueUtc true_utc, std::size_t& checked) {
  std::int64_t worst = 0;
  checked = 0;
  if (r.gnss.empty()) return worst;
  const std::int64_t first_fix_ns = r.gnss.front().t_ns;
  for (const NavState& nav : r.nav) {
    if (nav.t_ns < first_fix_ns + 20 * kMs) continue;  // the cycle after the fix arrived
    EXPECT_TRUE(nav.validity & kNavUtcFromGnss) << nav.t_ns;
    worst = std::max(worst, std::abs(nav.utc_ns - true_utc(nav.t_ns)));
    ++checked;
  }
  return worst;
}

TEST(PublishedUtc, SimulatedRobotWithinAMillisecondOfTheSimulatorsTruth) {
  const std::string start_utc = "2025-06-21T10:30:00Z";
  const RunResult r = run_service(
      "[runtime]\nlock_memory = false\n"
      "[[source]]\nplugin = \"sim\"\nspeed = \"max\"\nduration_s = 20.0\nstart_utc = \"" + start_utc + "\"\n"
      "[estimator]\nprimary = \"ekf\"\nfallback = \"complementary\"\n");
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_FALSE(r.imu.empty());
  ASSERT_GT(r.gnss.size(), 50u);
  for (const GnssFix& f : r.gnss) EXPECT_EQ(f.latency_ns, 0) << "the simulator stamps the epoch itself";
  // The sim's truth: the sample at simulated time t (its first IMU sample is t = 0) is at
  // start_utc + t.
  const std::int64_t start_utc_ns = *sim::parse_utc_ns(start_utc);
  std::size_t checked = 0;
  const std::int64_t worst = worst_utc_error_ns(
      r, [&](std::int64_t t_ns) { return sim::true_utc_ns(start_utc_ns, t_ns - r.imu.front().t_ns); }, checked);
  EXPECT_GT(checked, 1500u);
  EXPECT_LE(worst, 1 * kMs);
}

// The NaveGo drive under a temporary folder whose dataset.toml adds `extra` (its data linked).
std::filesystem::path navego_with(const test::TempDir& dir, const std::string& extra) {
  const std::filesystem::path navego = test::data_dir() / "nav" / "navego_synthetic_adis16405";
  for (const char* sub : {"imu0", "gnss0", "state_groundtruth_estimate0"}) {
    std::filesystem::create_directory_symlink(navego / sub, dir.path() / sub);
  }
  std::ifstream in(navego / "dataset.toml");
  const std::string toml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Top-level keys go before the first table.
  const std::size_t table = toml.find("\n[");
  dir.write("dataset.toml", toml.substr(0, table + 1) + extra + "\n" + toml.substr(table + 1));
  return dir.path();
}

RunResult replay_navego(const std::filesystem::path& folder) {
  return run_service("[runtime]\nlock_memory = false\n"
                     "[[source]]\nplugin = \"replay\"\nspeed = \"max\"\nstop_s = 60.0\npath = \"" +
                     folder.string() + "\"\n[estimator]\nprimary = \"ekf\"\n");
}

// gnss_time_utc_start: the NMEA time of data time 0.
std::int64_t navego_utc(std::int64_t t_ns) {
  return 1'709'294'400LL * 1'000'000'000 + t_ns;  // 2024-03-01T12:00:00Z
}

TEST(PublishedUtc, ReplayedReceiverWithADeclaredLatencyIsTrue) {
  const test::TempDir dir;
  const RunResult r = replay_navego(navego_with(dir, "gnss_latency_s = 0.05"));
  ASSERT_GT(r.gnss.size(), 100u);
  for (const GnssFix& f : r.gnss) EXPECT_EQ(f.latency_ns, 50 * kMs);
  std::size_t checked = 0;
  EXPECT_LE(worst_utc_error_ns(r, navego_utc, checked), 1 * kMs);
  EXPECT_GT(checked, 5000u);
}

TEST(PublishedUtc, ReplayedReceiverOfUnknownLatencyIsLateByIt) {
  const test::TempDir dir;
  const RunResult r = replay_navego(navego_with(dir, ""));
  ASSERT_GT(r.gnss.size(), 100u);
  for (const GnssFix& f : r.gnss) EXPECT_EQ(f.latency_ns, -1);
  std::size_t checked = 0;
  const std::int64_t worst = worst_utc_error_ns(r, navego_utc, checked);
  EXPECT_GT(checked, 5000u);
  // Taken at reception: every estimate's UTC is the 50 ms the receiver took, late.
  EXPECT_GE(worst, 49 * kMs);
  EXPECT_LE(worst, 51 * kMs);
}

}  // namespace
