// The nav data sets' gnss0/nmea.log (timestamp_ns,sentence) decode to one fix per epoch at their
// GNSS rate, stamped with the log's reception times, with the date of dataset.toml.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "insd/nmea/fix_assembler.hpp"
#include "test_data.hpp"

namespace insd::nmea {
namespace {

struct Decoded {
  std::vector<GnssFix> fixes;
  std::set<std::string> times;  // distinct sentence times in the log
  Counters counters;
};

Decoded decode(const std::string& dataset) {
  Decoded d;
  FixAssembler a;
  for (const std::string& line : testing::read_lines(testing::data_dir() + "/nav/" + dataset + "/gnss0/nmea.log")) {
    const auto comma = line.find(',');
    const std::int64_t t = std::stoll(line.substr(0, comma));
    const std::string sentence = line.substr(comma + 1);
    d.times.insert(sentence.substr(7, sentence.find(',', 7) - 7));
    if (auto f = a.feed(sentence, t)) d.fixes.push_back(*f);
    if (auto f = a.poll(t)) d.fixes.push_back(*f);
  }
  if (auto f = a.poll(0, true)) d.fixes.push_back(*f);
  d.counters = a.counters();
  return d;
}

void expect_rate(const Decoded& d, double rate_hz) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  ASSERT_EQ(d.fixes.size(), d.times.size());
  EXPECT_EQ(d.counters.total_rejected(), 0u);
  // 2024-03-01T12:00:00Z (dataset.toml gnss_time_utc_start) at t = 50 ms.
  const std::int64_t start_utc_ns = days_from_civil(2024, 3, 1) * kNsPerDay + 12LL * 3600 * kNsPerSecond;
  EXPECT_EQ(d.fixes.front().utc_ns, start_utc_ns);
  for (std::size_t i = 0; i < d.fixes.size(); ++i) {
    const GnssFix& f = d.fixes[i];
    ASSERT_EQ(f.fix_type, FixType::k3D) << i;
    ASSERT_TRUE(f.flags & kGnssHasUtcDate);
    ASSERT_TRUE(f.flags & kGnssHasVelocity);
    // The data sets' GGA carry geoid separation 0: ellipsoidal and MSL heights coincide.
    ASSERT_EQ(f.alt_hae_m, f.alt_msl_m);
    if (i > 0) {
      ASSERT_EQ(f.t_ns - d.fixes[i - 1].t_ns, period_ns) << i;
      ASSERT_EQ(f.utc_ns - d.fixes[i - 1].utc_ns, period_ns) << i;
    }
  }
}

TEST(NavDatasets, GnssInsSimDecodesOneFixPerEpochAt10Hz) {
  const Decoded d = decode("gnss_ins_sim_mid_accuracy");
  EXPECT_EQ(d.fixes.size(), 7325u);  // 732.4 s at 10 Hz, both ends included
  expect_rate(d, 10.0);
  EXPECT_NEAR(d.fixes.front().lat_deg, 32.0 + 0.00156 / 60.0, 1e-12);
  EXPECT_NEAR(d.fixes.front().lon_deg, 119.0 + 59.99206 / 60.0, 1e-12);
}

TEST(NavDatasets, NavegoDecodesOneFixPerEpochAt5Hz) {
  const Decoded d = decode("navego_synthetic_adis16405");
  EXPECT_EQ(d.fixes.size(), 2187u);  // 437.2 s at 5 Hz, both ends included
  expect_rate(d, 5.0);
  EXPECT_NEAR(d.fixes.front().lat_deg, -(32.0 + 49.84712 / 60.0), 1e-12);
  EXPECT_NEAR(d.fixes.front().speed_m_s, 0.077 * 1852.0 / 3600.0, 1e-12);
}

}  // namespace
}  // namespace insd::nmea
