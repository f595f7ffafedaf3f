// Accuracy of position_model "ins" on the NaveGo synthetic drive (ADIS16405-class IMU, 5 Hz
// GNSS with 5/5/10 m noise, no magnetometer, never at rest), with and without three 30 s GNSS
// outages while driving at 16 m/s, and the seed's model beside it. The drive goes through the
// real NMEA parser and insd_eval's metrics; each configuration runs once per test binary.
//
// Thresholds are the figures this estimator achieves plus a 10 % margin (the run is
// deterministic); the horizontal threshold (0.57 m) is also under NaveGo's own 0.58 m.
// `ins_drive_report` prints the full table for both drives.
#include <cmath>
#include <memory>
#include <type_traits>

#include <gtest/gtest.h>

#include "drive_runner.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/seed_position.hpp"

namespace insd::ins::testing {
namespace {

const std::vector<Outage> kOutages{{100, 130}, {200, 230}, {300, 330}};

// Achieved (ins_drive_report, this commit) -> threshold. Vertical 0.874 m and pitch 0.348 deg do
// NOT meet NaveGo's 0.44 m / 0.28 deg: NaveGo's run is given the true initial attitude, the
// static biases and a GNSS vertical velocity, none of which reaches insd through GGA + RMC.
constexpr double kHorizontalM = 0.57;     // 0.518 (NaveGo's own 0.58)
constexpr double kVelocityMS = 0.086;     // 0.078
constexpr double kVerticalM = 0.96;       // 0.874
constexpr double kRollDeg = 0.585;        // 0.531
constexpr double kPitchDeg = 0.383;       // 0.348
constexpr double kYawDeg = 0.068;         // 0.062
constexpr double kOutageMeanM = 1.96;     // 1.78
constexpr double kOutageMaxM = 3.03;      // 2.74
constexpr double kOutageRunHorizontalM = 0.76;  // 0.694
// Warm start: the same drive again, warm-started with the biases the cold run ended with (what the
// state file carries into a restart). Like NaveGo's run it then starts from known biases, and its
// attitude beats NaveGo's 1.01 / 0.28 deg; the vertical stays pitch-limited (no GNSS vertical
// velocity in NMEA): 0.704 m.
constexpr double kWarmRollDeg = 0.077;    // 0.070
constexpr double kWarmPitchDeg = 0.087;   // 0.079
constexpr double kWarmVerticalM = 0.77;   // 0.704
// What-if: the same cold run with the GNSS vertical velocity NaveGo's filter had (truth + 0.05 m/s
// noise on every fix, as a u-blox receiver's PUBX,00 would bring it): pitch then meets NaveGo's
// 0.28 deg from a cold start, and the vertical drops by almost half (0.478 m), still above its 0.44 m.
constexpr double kVdPitchDeg = 0.092;     // 0.083
constexpr double kVdVerticalM = 0.53;     // 0.478
constexpr double kVdSigmaMS = 0.05;

struct Result {
  eval::Scores scores;
  std::vector<OutageError> outage;
  double yaw_moving_deg = kNaN;
};

template <typename Est>
Result run_one(const DriveData& data, const std::vector<Outage>& outages,
               const LearntBiases* warm = nullptr, LearntBiases* learnt = nullptr,
               double vel_down_sigma_m_s = 0.0) {
  Est est;
  const toml::table none;
  const PluginConfig cfg{none, "test", "", asl::site_info_of(data.info)};
  EXPECT_TRUE(est.configure(cfg).is_ok());
  if constexpr (std::is_same_v<Est, InsEstimator>) {
    if (warm != nullptr) est.warm_start_biases(warm->gyro_rad_s, warm->accel_m_s2);
  }
  const DriveRun run = run_drive_with_vertical_velocity(est, data, outages, vel_down_sigma_m_s);
  if (learnt != nullptr) *learnt = final_biases(run);
  Result r;
  const eval::Evaluation ev = score(data, run);
  EXPECT_TRUE(ev.ok) << ev.problem;
  r.scores = ev.scores;
  r.outage = outage_errors(data, run, outages);
  r.yaw_moving_deg = heading_rmse_moving_deg(data, run, 2.0);
  return r;
}

class NavegoDrive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const DriveData data = load_drive(data_dir() / "nav" / "navego_synthetic_adis16405");
    LearntBiases learnt;
    with_gnss_ = std::make_unique<Result>(run_one<InsEstimator>(data, {}, nullptr, &learnt));
    warm_ = std::make_unique<Result>(run_one<InsEstimator>(data, {}, &learnt));
    with_outages_ = std::make_unique<Result>(run_one<InsEstimator>(data, kOutages));
    seed_outages_ = std::make_unique<Result>(run_one<SeedPosition>(data, kOutages));
    with_vd_ = std::make_unique<Result>(run_one<InsEstimator>(data, {}, nullptr, nullptr, kVdSigmaMS));
  }
  static void TearDownTestSuite() {
    with_gnss_.reset();
    warm_.reset();
    with_outages_.reset();
    seed_outages_.reset();
    with_vd_.reset();
  }
  static std::unique_ptr<Result> with_gnss_, warm_, with_outages_, seed_outages_, with_vd_;
};

std::unique_ptr<Result> NavegoDrive::with_gnss_, NavegoDrive::warm_, NavegoDrive::with_outages_,
    NavegoDrive::seed_outages_, NavegoDrive::with_vd_;

double mean_of(const std::vector<OutageError>& e) {
  double s = 0.0;
  for (const auto& x : e) s += x.horizontal_m;
  return s / static_cast<double>(e.size());
}
double max_of(const std::vector<OutageError>& e) {
  double m = 0.0;
  for (const auto& x : e) m = std::max(m, x.horizontal_m);
  return m;
}

TEST_F(NavegoDrive, HorizontalVelocityAndVerticalErrorsStayWithinAchieved) {
  const eval::Scores& s = with_gnss_->scores;
  EXPECT_LT(s.horizontal_rmse_m, kHorizontalM);
  EXPECT_LT(s.velocity_rmse_m_s, kVelocityMS);
  EXPECT_LT(s.vertical_rmse_m, kVerticalM);
}

TEST_F(NavegoDrive, AttitudeErrorsStayWithinAchieved) {
  const eval::Scores& s = with_gnss_->scores;
  EXPECT_LT(s.roll_rmse_deg, kRollDeg);
  EXPECT_LT(s.pitch_rmse_deg, kPitchDeg);
  EXPECT_LT(s.yaw_rmse_deg, kYawDeg);
  EXPECT_LT(with_gnss_->yaw_moving_deg, 1.0);  // goal: heading < 1 deg once moving
}

TEST_F(NavegoDrive, AWarmStartFromSavedBiasesBeatsNavegosAttitude) {
  const eval::Scores& w = warm_->scores;
  EXPECT_LT(w.roll_rmse_deg, kWarmRollDeg);
  EXPECT_LT(w.pitch_rmse_deg, kWarmPitchDeg);
  EXPECT_LT(w.vertical_rmse_m, kWarmVerticalM);
  // The cold start's attitude error is mostly its first seconds (a 3 deg/s gyro bias and a
  // 0.5 m/s^2 accelerometer bias to learn while accelerating): the warm start removes most of it.
  EXPECT_LT(w.pitch_rmse_deg, 0.5 * with_gnss_->scores.pitch_rmse_deg);
  EXPECT_LT(w.horizontal_rmse_m, kHorizontalM);
}

TEST_F(NavegoDrive, AGnssVerticalVelocityFixesPitchFromAColdStartAndTheVertical) {
  const eval::Scores& v = with_vd_->scores;
  EXPECT_LT(v.pitch_rmse_deg, kVdPitchDeg);
  EXPECT_LT(v.pitch_rmse_deg, 0.28);  // NaveGo's, which had this information
  EXPECT_LT(v.vertical_rmse_m, kVdVerticalM);
  EXPECT_LT(v.vertical_rmse_m, 0.7 * with_gnss_->scores.vertical_rmse_m);
  EXPECT_LT(v.horizontal_rmse_m, kHorizontalM);
}

TEST_F(NavegoDrive, DeadReckonsThroughThirtySecondOutages) {
  ASSERT_EQ(with_outages_->outage.size(), kOutages.size());
  EXPECT_LT(mean_of(with_outages_->outage), kOutageMeanM);
  EXPECT_LT(max_of(with_outages_->outage), kOutageMaxM);
  EXPECT_LT(with_outages_->scores.horizontal_rmse_m, kOutageRunHorizontalM);
}

TEST_F(NavegoDrive, SeedModelDriftsFarMoreInOutagesThanTheIns) {
  // The seed's high-pass filters take a constant 16 m/s for drift: hundreds of metres in 30 s.
  EXPECT_GT(mean_of(seed_outages_->outage), 10.0 * mean_of(with_outages_->outage));
}

}  // namespace
}  // namespace insd::ins::testing
