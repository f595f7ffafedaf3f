#include <gtest/gtest.h>

#include <cmath>

#include "insd/eval/evaluate.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::eval {
namespace {

using navmath::deg_to_rad;

// A truth that turns and tilts over 10 s at 100 Hz, every sample moving.
std::vector<TruthSample> moving_truth() {
  std::vector<TruthSample> t;
  for (int i = 0; i < 1000; ++i) {
    TruthSample s;
    s.t_ns = std::int64_t{i} * 10'000'000;
    const double x = i * 0.01;
    s.q_nb = navmath::quat_from_euler(0.3 * std::sin(x), 0.2 * std::cos(0.7 * x), 0.5 * x);
    s.attitude_valid = true;
    s.p_ned_m = {5.0 * x, 2.0 * x, -0.1 * x};
    s.v_ned_m_s = {5.0, 2.0, -0.1};
    t.push_back(s);
  }
  return t;
}

asl::DatasetInfo info(std::string metric) {
  asl::DatasetInfo i;
  i.metric = std::move(metric);
  i.origin_lat_deg = 45.0;
  i.origin_lon_deg = 7.0;
  i.origin_alt_m = 300.0;
  return i;
}

// An estimate at 50 Hz (so it is interpolated) built from the truth through `perturb`.
template <typename F>
EstimateTrack estimate_from(const std::vector<TruthSample>& truth, const asl::DatasetInfo& inf, F perturb) {
  std::vector<EstimateSample> out;
  const navmath::wgs84::Geodetic origin{deg_to_rad(inf.origin_lat_deg), deg_to_rad(inf.origin_lon_deg),
                                        inf.origin_alt_m};
  for (std::size_t i = 0; i < truth.size(); i += 2) {
    EstimateSample e;
    e.t_ns = truth[i].t_ns;
    Eigen::Quaterniond q = truth[i].q_nb;
    Eigen::Vector3d p = navmath::to_eigen(truth[i].p_ned_m);
    perturb(q, p, e);
    e.q_nb = navmath::to_array(q);
    const navmath::wgs84::Geodetic g = navmath::wgs84::geodetic_from_ned(origin, p);
    e.lla = {navmath::rad_to_deg(g.lat_rad), navmath::rad_to_deg(g.lon_rad), g.alt_m};
    // The estimator's own origin (its first fix) is somewhere else: p_ned is not what is scored.
    e.p_ned_m = {p.x() + 123.0, p.y() - 45.0, p.z()};
    e.v_ned_m_s = truth[i].v_ned_m_s;
    out.push_back(e);
  }
  return EstimateTrack(std::move(out));
}

TEST(Evaluate, EstimateEqualToTruthScoresZero) {
  const auto truth = moving_truth();
  const auto inf = info("navigation");
  const auto est = estimate_from(truth, inf, [](auto&, auto&, auto&) {});
  const Evaluation ev = evaluate(truth, inf, est);
  ASSERT_TRUE(ev.ok) << ev.problem;
  EXPECT_GT(ev.scores.scored, 900u);
  EXPECT_LT(ev.scores.total_rmse_deg, 0.05);  // slerp between 50 Hz samples of a smooth motion
  EXPECT_LT(ev.scores.horizontal_rmse_m, 1e-3);
  EXPECT_LT(ev.scores.vertical_rmse_m, 1e-3);
  EXPECT_LT(ev.scores.velocity_rmse_m_s, 1e-9);
  EXPECT_LT(ev.scores.yaw_rmse_deg, 0.05);
  EXPECT_TRUE(std::isnan(ev.scores.nees_attitude));  // no variances recorded
}

TEST(Evaluate, ConstantHeadingErrorGivesThatHeadingRmseAndNoInclination) {
  const auto truth = moving_truth();
  const auto inf = info("broad");
  const auto est = estimate_from(truth, inf, [](Eigen::Quaterniond& q, auto&, auto&) {
    q = Eigen::Quaterniond(Eigen::AngleAxisd(deg_to_rad(3.0), Eigen::Vector3d::UnitZ())) * q;
  });
  const Evaluation ev = evaluate(truth, inf, est);
  ASSERT_TRUE(ev.ok) << ev.problem;
  EXPECT_NEAR(ev.scores.heading_rmse_deg, 3.0, 0.05);
  EXPECT_NEAR(ev.scores.total_rmse_deg, 3.0, 0.05);
  EXPECT_LT(ev.scores.inclination_rmse_deg, 0.05);
  EXPECT_TRUE(std::isnan(ev.scores.horizontal_rmse_m));  // broad metric: attitude only
}

TEST(Evaluate, PositionErrorIsScoredAgainstTheDatasetOrigin) {
  const auto truth = moving_truth();
  const auto inf = info("navigation");
  const auto est = estimate_from(truth, inf, [](auto&, Eigen::Vector3d& p, EstimateSample& e) {
    p += Eigen::Vector3d(3.0, 4.0, -2.0);
    e.pos_var_m2 = {25.0, 25.0, 4.0};
  });
  const Evaluation ev = evaluate(truth, inf, est);
  ASSERT_TRUE(ev.ok) << ev.problem;
  EXPECT_NEAR(ev.scores.horizontal_rmse_m, 5.0, 1e-3);
  EXPECT_NEAR(ev.scores.horizontal_max_m, 5.0, 1e-3);
  EXPECT_NEAR(ev.scores.vertical_rmse_m, 2.0, 1e-3);
  // NEES = 9/25 + 16/25 + 4/4 = 2.
  EXPECT_NEAR(ev.scores.nees_position, 2.0, 1e-3);
}

TEST(Evaluate, SkipsSamplesNotMovingOrWithoutTruth) {
  auto truth = moving_truth();
  const auto inf = info("broad");
  const auto est = estimate_from(truth, inf, [](Eigen::Quaterniond& q, auto&, auto&) {
    q = Eigen::Quaterniond(Eigen::AngleAxisd(deg_to_rad(2.0), Eigen::Vector3d::UnitX())) * q;
  });
  for (std::size_t i = 0; i < 300; ++i) truth[i].moving = false;
  for (std::size_t i = 300; i < 400; ++i) truth[i].attitude_valid = false;
  const Evaluation ev = evaluate(truth, inf, est);
  ASSERT_TRUE(ev.ok) << ev.problem;
  EXPECT_EQ(ev.scores.scored, 600u - 1u);  // the very last truth sample is past the last estimate
  EXPECT_NEAR(ev.scores.inclination_rmse_deg, 2.0, 0.05);
}

TEST(Evaluate, AttitudeNeesUsesWorldAxisVariances) {
  const auto truth = moving_truth();
  const auto inf = info("broad");
  const auto est = estimate_from(truth, inf, [](Eigen::Quaterniond& q, auto&, EstimateSample& e) {
    q = Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY())) * q;
    e.att_var_rad2 = {1e-4, 1e-4, 1e-4};
  });
  const Evaluation ev = evaluate(truth, inf, est);
  ASSERT_TRUE(ev.ok) << ev.problem;
  EXPECT_NEAR(ev.scores.nees_attitude, 1.0, 0.05);
}

TEST(Evaluate, EnuReferencedEstimateIsReportedNotScored) {
  const auto truth = moving_truth();
  const auto inf = info("broad");
  const auto est = estimate_from(truth, inf, [](Eigen::Quaterniond& q, auto&, auto&) {
    q = navmath::enu_attitude_from_ned(q);
  });
  const Evaluation ev = evaluate(truth, inf, est);
  EXPECT_FALSE(ev.ok);
  EXPECT_NE(ev.problem.find("frame mismatch"), std::string::npos) << ev.problem;
}

TEST(Evaluate, BodyFramesThatCannotBeConvertedAreReported) {
  const auto truth = moving_truth();
  auto inf = info("broad");
  inf.body_frame = BodyFrame::kSensor;
  const auto est = estimate_from(truth, inf, [](auto&, auto&, auto&) {});
  EvalOptions opt;
  opt.estimate_body_frame_known = true;
  opt.estimate_body_frame = BodyFrame::kFrd;
  const Evaluation ev = evaluate(truth, inf, est, opt);
  EXPECT_FALSE(ev.ok);
  EXPECT_NE(ev.problem.find("body frame"), std::string::npos) << ev.problem;
}

TEST(Evaluate, FluEstimateIsConvertedToAnFrdTruth) {
  const auto truth = moving_truth();
  const auto inf = info("broad");  // body FRD
  const Eigen::Quaterniond c(navmath::flu_from_frd());
  const auto est = estimate_from(truth, inf, [&](Eigen::Quaterniond& q, auto&, auto&) { q = q * c; });
  EvalOptions opt;
  opt.estimate_body_frame_known = true;
  opt.estimate_body_frame = BodyFrame::kFlu;
  const Evaluation ev = evaluate(truth, inf, est, opt);
  ASSERT_TRUE(ev.ok) << ev.problem;
  EXPECT_LT(ev.scores.total_rmse_deg, 0.05);
  // Unconverted, the same estimate is a 180 deg roll error: detected.
  EXPECT_FALSE(evaluate(truth, inf, est).ok);
}

TEST(Evaluate, NoTimeOverlapIsReported) {
  const auto truth = moving_truth();
  const auto inf = info("broad");
  const auto est = estimate_from(truth, inf, [](auto&, auto&, auto&) {});
  EvalOptions opt;
  opt.time_offset_ns = 1'000'000'000'000;
  const Evaluation ev = evaluate(truth, inf, est, opt);
  EXPECT_FALSE(ev.ok);
  EXPECT_NE(ev.problem.find("aligned"), std::string::npos) << ev.problem;
}

TEST(TruthInNed, ConvertsEnuTruthToNed) {
  asl::TruthTable t;
  t.has_position = true;
  asl::TruthRow r;
  r.t_ns = 1;
  // Body x pointing north in ENU: a +90 deg turn about ENU up from east.
  const Eigen::Quaterniond q_enu(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  r.q = navmath::to_array(q_enu);
  r.p_m = {1.0, 2.0, 3.0};  // E, N, U
  t.rows.push_back(r);
  asl::DatasetInfo inf;
  inf.world_frame = asl::WorldFrame::kEnu;
  const auto out = truth_in_ned(t, inf);
  ASSERT_EQ(out.size(), 1u);
  const Eigen::Vector3d x_ned = out[0].q_nb * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_ned.x(), 1.0, 1e-12);  // north
  EXPECT_DOUBLE_EQ(out[0].p_ned_m[0], 2.0);
  EXPECT_DOUBLE_EQ(out[0].p_ned_m[1], 1.0);
  EXPECT_DOUBLE_EQ(out[0].p_ned_m[2], -3.0);
}

}  // namespace
}  // namespace insd::eval
