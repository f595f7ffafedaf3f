// A simulated UAV flight written to disk (plugins/sim/flights/record_flight.cmake, what the
// uav_flights target runs: sim in lockstep -> recorder with raw = true) is an ASL data set that
// the replay source feeds back bit for bit and insd-eval scores.
#include <stdlib.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../e2e/run_process.hpp"
#include "../eval/temp_dir.hpp"

namespace insd::sim {
namespace {

using test::read_text;

// A JSON number field of insd-eval --json's output (NaN when absent).
double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+)");
  std::smatch m;
  return std::regex_search(json, m, re) ? std::stod(m[1].str()) : std::nan("");
}

std::size_t data_rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty() && line[0] != '#';
  return n;
}

TEST(UavFlightDataset, RecordsReplaysBitForBitAndScores) {
  test::TempDir tmp;
  const std::string src = test::source_dir(), bin = test::env_or("INSD_BIN_DIR", "build/release/bin");
  // The survey flight, cut to its first 80 s (take-off, spin, first legs) with an outage at 60-70 s.
  std::string flight = read_text(src + "/plugins/sim/flights/uav_survey.toml");
  ASSERT_FALSE(flight.empty());
  flight = std::regex_replace(flight, std::regex("duration_s = 258\\.0"), "duration_s = 80.0");
  flight = std::regex_replace(flight, std::regex("gps_outages = \\[\\[130\\.0, 150\\.0\\]\\]"),
                              "gps_outages = [[60.0, 70.0]]");
  const std::filesystem::path config = tmp.write("uav_short.toml", flight);
  const std::filesystem::path data = tmp.path() / "nav" / "uav_short";
  // cmake is a program of the build machine: it runs natively and puts the emulator (if any) in
  // front of insd itself.
  const std::string wrapper = test::env_or("INSD_TEST_EXEC_WRAPPER", "");
  unsetenv("INSD_TEST_EXEC_WRAPPER");
  const test::ProcessResult rec = test::run_process(
      {INSD_CMAKE_COMMAND, "-DINSD=" + bin + "/insd", "-DPLUGINS=" + test::env_or("INSD_PLUGIN_PATH", ""),
       "-DCONFIG=" + config.string(), "-DOUT=" + data.string(), "-DEXEC_WRAPPER=" + wrapper, "-P",
       src + "/plugins/sim/flights/record_flight.cmake"});
  if (!wrapper.empty()) setenv("INSD_TEST_EXEC_WRAPPER", wrapper.c_str(), 1);
  ASSERT_EQ(rec.exit_code, 0) << rec.output;

  const std::string info = read_text(data / "dataset.toml");
  EXPECT_NE(info.find("vehicle = \"multirotor\""), std::string::npos) << info;
  EXPECT_NE(info.find("truth = \"navigation\""), std::string::npos) << info;
  EXPECT_NE(info.find("gnss_time_utc_start = \"2026-06-15T10:00:00Z\""), std::string::npos) << info;
  EXPECT_NE(info.find("[origin]\nlat_deg = 47.408"), std::string::npos) << info;
  EXPECT_EQ(data_rows(data / "imu0" / "data.csv"), 16000u);  // 80 s at 200 Hz
  EXPECT_EQ(data_rows(data / "mag0" / "data.csv"), 8000u);
  EXPECT_EQ(data_rows(data / "state_groundtruth_estimate0" / "data.csv"), 16000u);
  // GGA + RMC per fix at 5 Hz, none in the outage: (80 - 10) s * 5 Hz fixes.
  EXPECT_EQ(data_rows(data / "gnss0" / "nmea.log"), 2u * 350u);

  // Replay it (ekf without the ground vehicle's constraint) and record again, raw streams too.
  const std::filesystem::path replayed = tmp.path() / "replayed";
  const std::string replay_config =
      "[runtime]\nrate_hz = 100\nlock_memory = false\nmode = \"lockstep\"\n"
      "[[source]]\nplugin = \"replay\"\npath = \"" + data.string() + "\"\nspeed = \"max\"\n"
      "[estimator]\nprimary = \"ekf\"\nvehicle = \"multirotor\"\n"
      "[estimator.ekf]\ngravity_m_s2 = 9.8068\nimu_rate_hz = 200.0\n"
      "[[sink]]\nplugin = \"recorder\"\npath = \"" + replayed.string() + "\"\nraw = true\n";
  const test::ProcessResult rep = test::run_process(
      {bin + "/insd", "--config", tmp.write("replay.toml", replay_config).string(), "--allow-unsafe-config"});
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  EXPECT_EQ(read_text(replayed / "imu0" / "data.csv"), read_text(data / "imu0" / "data.csv"));
  EXPECT_EQ(read_text(replayed / "mag0" / "data.csv"), read_text(data / "mag0" / "data.csv"));

  const test::ProcessResult eval = test::run_process(
      {bin + "/insd-eval", "--truth", data.string(), "--estimate", replayed.string(), "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  // Sanity of the data, not a benchmark of the ekf: a wrong frame or sign in the simulated sensors
  // would put the attitude tens of degrees and the position hundreds of metres off.
  const double total_deg = json_number(eval.output, "total_rmse_deg");
  const double horizontal_m = json_number(eval.output, "horizontal_rmse_m");
  EXPECT_LT(total_deg, 10.0) << eval.output;
  EXPECT_LT(horizontal_m, 20.0) << eval.output;
  std::cout << "replayed 80 s survey: attitude " << total_deg << " deg, horizontal " << horizontal_m << " m\n";
}

}  // namespace
}  // namespace insd::sim
