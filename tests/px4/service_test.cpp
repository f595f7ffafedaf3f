// The service itself: insd flies the simulated multirotor (10x real time) with a GNSS outage, the
// px4_dds sink publishes from the plugin loaded by insd, px4-fastdds-echo (Fast DDS) receives:
// frames PX4 knows, unit quaternions, qualities of the documented scale, realtime timestamps and
// the AMSL altitude (the ellipsoidal height less the receiver's geoid separation, 48 m here).
// The variance growth itself is asserted on the estimator (estimator_mapping_test.cpp): the UAV
// models of the estimators are not built yet, so this flight fails over to the fallback.
#include <cmath>
#include <fstream>
#include <sstream>

#include "px4_test_support.hpp"

namespace insd::px4 {
namespace {

using namespace std::chrono_literals;

std::string bin(const std::string& name) { return dds::test::env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/" + name; }

std::vector<double> numbers(const std::string& line) {
  std::istringstream in(line);
  std::vector<double> out;
  std::string w;
  in >> w;  // kind
  while (in >> w) out.push_back(std::strtod(w.c_str(), nullptr));
  return out;
}

TEST(Px4Service, GnssOutageSeenThroughFastDds) {
  const std::string ns = dds::test::unique_namespace("svc");
  const std::string cfg_path = "/tmp/insd_px4_service_" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream cfg(cfg_path);
    cfg << "[runtime]\nrate_hz = 100\npriority = 1\nlock_memory = false\n\n"
        << "[[source]]\nplugin = \"sim\"\nvehicle = \"multirotor\"\nspeed = 10.0\nduration_s = 80.0\nrandom_seed = 3\n"
        << "origin_alt_m = 548.0\ngeoid_separation_m = 48.0\ngps_outages = [[50.0, 65.0]]\n\n"
        << "[estimator]\nprimary = \"ekf\"\nfallback = \"complementary\"\nvehicle = \"multirotor\"\n\n"
        << "[[sink]]\nplugin = \"px4_dds\"\ndomain = " << dds::test::test_domain() << "\nnamespace = \"" << ns
        << "\"\nrate_hz = 50.0\ncyclone_config = \"" << dds::test::loopback_config() << "\"\n";
  }
  auto echo = dds::test::spawn_process(
      {bin("px4-fastdds-echo"), "--domain", std::to_string(dds::test::test_domain()), "--namespace", ns});
  // The reader first: best effort keeps nothing for a late reader.
  std::this_thread::sleep_for(1500ms);
  const auto started_us = static_cast<double>(dds::realtime_now_ns() / 1000);
  auto insd = dds::test::spawn_process({bin("insd"), "--config", cfg_path}, true);
  ASSERT_TRUE(insd->wait_for(90s)) << "insd did not finish the flight";
  EXPECT_TRUE(insd->succeeded());
  const auto finished_us = static_cast<double>(dds::realtime_now_ns() / 1000);
  std::this_thread::sleep_for(500ms);
  echo->interrupt_and_wait();
  std::remove(cfg_path.c_str());

  std::vector<std::vector<double>> odom, agp;
  for (const std::string& l : echo->lines()) {
    if (l.rfind("odom ", 0) == 0) odom.push_back(numbers(l));
    if (l.rfind("agp ", 0) == 0) agp.push_back(numbers(l));
  }
  // At 10x real time the 100 Hz cycle holds 100 ms of flight: about 10 estimates a simulated
  // second, all under the 50 Hz gate, 800 in all (the first ones go before discovery completes).
  ASSERT_GT(odom.size(), 400u);
  ASSERT_GT(agp.size(), 50u);
  // odom numbers: 0 ts, 1 ts_sample, 2 pose_frame, 3-5 position, 6-9 q, 10 vel frame,
  // 11-13 velocity, 14-16 rate, 17-19 pos var, 20-22 att var, 23-25 vel var, 26 reset, 27 quality
  for (const auto& v : odom) {
    ASSERT_EQ(v.size(), 28u);
    EXPECT_TRUE(v[2] == 1.0 || v[2] == 2.0) << "NED or FRD, never UNKNOWN";
    EXPECT_EQ(v[10], 1.0);
    EXPECT_GE(v[0], started_us);  // realtime microseconds of this run
    EXPECT_LE(v[0], finished_us);
    const double q = v[27];
    EXPECT_TRUE(q == 0 || q == 1 || q == 10 || q == 25 || q == 50 || q == 75 || q == 100) << q;
    if (std::isnan(v[6])) {
      EXPECT_EQ(q, 0.0) << "no attitude (before alignment): quality invalid";
    } else {
      EXPECT_NEAR(std::hypot(std::hypot(v[6], v[7]), std::hypot(v[8], v[9])), 1.0, 1e-5) << "unit quaternion";
    }
  }
  // agp numbers: 0 ts, 1 ts_sample, 2 id, 3 source, 4 lat, 5 lon, 6 alt, 7 eph, 8 epv, 9 reset
  for (const auto& v : agp) {
    ASSERT_TRUE(std::isfinite(v[6]));
    EXPECT_GT(v[6], 485.0);  // AMSL: 500 m at the take-off point, the flight climbs to 30 m
    EXPECT_LT(v[6], 535.0);  // never the ellipsoidal 548 + height
    EXPECT_GT(v[7], 0.0);
  }
}

}  // namespace
}  // namespace insd::px4
