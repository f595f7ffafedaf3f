// Gyro bias at rest, its refusal when the device moved, and the accelerometer six-position
// calibration on synthetic still periods.
#include <gtest/gtest.h>

#include <random>

#include "insd/calibration/gyro_bias.hpp"
#include "insd/calibration/six_position.hpp"
#include "insd/calibration/static_detector.hpp"

using namespace insd;
using namespace insd::calibration;

namespace {

constexpr double kG = 9.80665;
constexpr double kRate_hz = 100.0;

struct ImuGen {
  std::mt19937 rng{3};
  std::normal_distribution<double> gyro_noise{0.0, 0.005}, accel_noise{0.0, 0.03};
  Eigen::Vector3d gyro_bias{0.02, -0.011, 0.0045};
  Eigen::Vector3d accel_offset{0.15, -0.22, 0.31};
  Eigen::Vector3d accel_gain{1.02, 0.97, 1.01};  // raw = gain .* true + offset
  std::int64_t t_ns = 0;
  std::vector<ImuSample> out;

  // `seconds` of samples with the given true specific force and rate.
  void hold(const Eigen::Vector3d& f_true, double seconds, const Eigen::Vector3d& w_true = Eigen::Vector3d::Zero()) {
    const auto n = static_cast<int>(seconds * kRate_hz);
    for (int i = 0; i < n; ++i) {
      ImuSample s;
      s.t_ns = t_ns;
      t_ns += static_cast<std::int64_t>(1e9 / kRate_hz);
      const Eigen::Vector3d a = accel_gain.cwiseProduct(f_true) + accel_offset;
      for (int k = 0; k < 3; ++k) {
        s.gyro_rad_s[static_cast<std::size_t>(k)] = w_true[k] + gyro_bias[k] + gyro_noise(rng);
        s.accel_m_s2[static_cast<std::size_t>(k)] = a[k] + accel_noise(rng);
      }
      out.push_back(s);
    }
  }
  // Turning between positions: a tumble the static detector must not take for a position.
  void tumble(double seconds) {
    const auto n = static_cast<int>(seconds * kRate_hz);
    for (int i = 0; i < n; ++i) {
      const double ph = 6.0 * i / kRate_hz;
      hold(kG * Eigen::Vector3d(std::sin(ph), std::cos(ph), 0.3).normalized(), 1.0 / kRate_hz,
           Eigen::Vector3d(1.5, -0.8, 0.6));
    }
  }
};

}  // namespace

TEST(GyroBias, IsTheMeanRateAtRest) {
  ImuGen gen;
  gen.hold({0, 0, -kG}, 10.0);
  const auto b = estimate_gyro_bias(gen.out);
  ASSERT_TRUE(b) << b.refusal;
  // 1000 samples of 0.005 rad/s noise: the mean is within ~5 sigma = 0.0008 rad/s.
  EXPECT_LT((b->bias_rad_s - gen.gyro_bias).cwiseAbs().maxCoeff(), 8e-4);
  EXPECT_NEAR(b->bias_sigma_rad_s.x(), 0.005 / std::sqrt(1000.0), 5e-5);
}

TEST(GyroBias, RefusesWhenTheDeviceRotated) {
  ImuGen gen;
  gen.hold({0, 0, -kG}, 5.0);
  gen.tumble(2.0);
  gen.hold({0, 0, -kG}, 3.0);
  const auto b = estimate_gyro_bias(gen.out);
  ASSERT_FALSE(b);
  EXPECT_NE(b.refusal.find("moved"), std::string::npos) << b.refusal;
}

TEST(GyroBias, RefusesWhenOnlyTheAccelerometerSawMotion) {
  // Pushed along a table without turning: the gyro alone would not notice.
  ImuGen gen;
  std::normal_distribution<double> shove(0.0, 1.0);
  for (int i = 0; i < 500; ++i) gen.hold(Eigen::Vector3d(shove(gen.rng), 0.0, -kG), 0.01);
  const auto b = estimate_gyro_bias(gen.out);
  ASSERT_FALSE(b);
  EXPECT_NE(b.refusal.find("accel std"), std::string::npos) << b.refusal;
}

TEST(GyroBias, RefusesTooFewSamples) {
  ImuGen gen;
  gen.hold({0, 0, -kG}, 0.2);
  EXPECT_FALSE(estimate_gyro_bias(gen.out));
}

TEST(StaticDetector, FindsEachHeldPositionAndNotTheTumbles) {
  ImuGen gen;
  gen.hold({0, 0, -kG}, 4.0);
  gen.tumble(2.0);
  gen.hold({kG, 0, 0}, 3.0);
  gen.tumble(2.0);
  gen.hold({0, kG, 0}, 1.0);  // too short to count
  const auto segs = find_static_segments(gen.out);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(face_of(segs[0].stats.accel_mean_m_s2), Face::kMinusZ);
  EXPECT_EQ(face_of(segs[1].stats.accel_mean_m_s2), Face::kPlusX);
}

TEST(SixPosition, RecoversOffsetAndScaleOfEachAxis) {
  ImuGen gen;
  const Eigen::Vector3d up[kFaces] = {{kG, 0, 0}, {-kG, 0, 0}, {0, kG, 0}, {0, -kG, 0}, {0, 0, kG}, {0, 0, -kG}};
  for (const auto& f : up) {
    gen.hold(f, 4.0);
    gen.tumble(1.5);
  }
  const auto segs = find_static_segments(gen.out);
  const auto cal = calibrate_six_position(segs, kG);
  ASSERT_TRUE(cal) << cal.refusal;
  // 400 samples per position at 0.03 m/s^2 noise: the means are good to ~0.0015 m/s^2.
  EXPECT_LT((cal->offset_m_s2 - gen.accel_offset).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((cal->scale - gen.accel_gain.cwiseInverse()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(cal->norm_rms_error_m_s2, 0.01);
  for (double t : cal->tilt_deg) EXPECT_LT(t, 0.5);
}

TEST(SixPosition, RefusesAndNamesTheMissingPositions) {
  ImuGen gen;
  gen.hold({0, 0, kG}, 4.0);
  gen.tumble(1.5);
  gen.hold({0, 0, -kG}, 4.0);
  const auto cal = calibrate_six_position(find_static_segments(gen.out), kG);
  ASSERT_FALSE(cal);
  EXPECT_NE(cal.refusal.find("+X, -X, +Y, -Y"), std::string::npos) << cal.refusal;
}

TEST(SixPosition, GuidanceNamesTheAxisToPointUp) {
  EXPECT_NE(face_guidance(Face::kMinusY).find("-Y up"), std::string::npos);
}
