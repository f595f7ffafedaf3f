// Displacements on the local position (libs/eval displacement.hpp): rest to rest and at rest.
#include <gtest/gtest.h>

#include "insd/eval/displacement.hpp"
#include "insd/eval/evaluate.hpp"

namespace insd::eval {
namespace {

constexpr std::int64_t kStep_ns = 10'000'000;  // 100 Hz

// 10 s at rest, 2 s at 0.5 m/s north (1 m), 10 s at rest. The local position measures 0.98 m and
// creeps 3 cm during the last rest; the absolute one wanders 1 m east during the first.
struct Scenario {
  std::vector<TruthSample> truth;
  EstimateTrack track;
};

Scenario scenario() {
  Scenario s;
  std::vector<EstimateSample> est;
  double x = 0.0;
  for (int i = 0; i <= 2200; ++i) {
    const double t = i * 0.01;
    const bool moving = t > 10.0 && t <= 12.0;
    if (moving) x += 0.5 * 0.01;
    TruthSample ts;
    ts.t_ns = i * kStep_ns;
    ts.p_ned_m = {x, 0.0, 0.0};
    ts.v_ned_m_s = {moving ? 0.5 : 0.0, 0.0, 0.0};
    s.truth.push_back(ts);
    EstimateSample e;
    e.t_ns = ts.t_ns;
    const double creep = t > 12.0 ? 0.03 * (t - 12.0) / 10.0 : 0.0;
    e.odom_ned_m = {0.98 * x + creep, 0.0, 0.0};
    e.p_ned_m = {x, t < 10.0 ? t / 10.0 : 1.0, 0.0};
    est.push_back(e);
  }
  s.track = EstimateTrack(std::move(est));
  return s;
}

TEST(Displacement, RestToRestAndAtRest) {
  const Scenario s = scenario();
  const DisplacementScores d = score_displacement(s.truth, s.track, 0);
  EXPECT_EQ(d.rests, 2u);
  EXPECT_NEAR(d.true_m, 1.0, 1e-9);
  EXPECT_NEAR(d.measured_m, 0.98 + 0.03, 1e-6);  // to the end of the last rest, creep included
  EXPECT_NEAR(d.error_m, 0.01, 1e-6);
  EXPECT_NEAR(d.rest_drift_max_m, 0.03, 1e-3);
  EXPECT_NEAR(d.rest_drift_absolute_max_m, 1.0, 1e-2);
}

TEST(Displacement, NothingWithoutALocalPosition) {
  Scenario s = scenario();
  std::vector<EstimateSample> est = s.track.samples();
  for (EstimateSample& e : est) e.odom_ned_m = kNaN3;
  const DisplacementScores d = score_displacement(s.truth, EstimateTrack(std::move(est)), 0);
  EXPECT_TRUE(std::isnan(d.measured_m));
  EXPECT_TRUE(std::isnan(d.rest_drift_max_m));
  EXPECT_FALSE(std::isnan(d.rest_drift_absolute_max_m));
}

}  // namespace
}  // namespace insd::eval
