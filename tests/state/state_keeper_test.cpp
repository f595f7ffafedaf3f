// The keeper between the estimator thread and the file: when it saves, what it saves, and how
// it fails.
#include "insd/core/state_keeper.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>

#include "../eval/temp_dir.hpp"

using namespace insd;
using namespace insd::core;
using insd::test::TempDir;

namespace {

// An estimator whose learnt state the test sets directly.
class FakeEstimator final : public Estimator {
 public:
  Status configure(const PluginConfig&) override { return Status::ok(); }
  void on_imu(const ImuSample&) override {}
  void on_mag(const MagSample&) override {}
  void on_gnss(const GnssFix&) override {}
  void output(NavState&) const override {}
  void reinitialise(const NavState&) override {}
  bool export_state(EstimatorState& out) const override {
    if (!learnt) return false;
    out = EstimatorState{};
    out.valid = kStateGyroBias;
    out.gyro_bias_rad_s = {bias_x, 0.0, 0.0};
    return true;
  }
  bool import_state(const EstimatorState& s) override {
    imported_bias_x = s.gyro_bias_rad_s[0];
    return true;
  }
  bool learnt = true;
  double bias_x = 0.01;
  double imported_bias_x = 0.0;
};

StateKeeperParams params(const std::string& path) {
  StateKeeperParams p;
  p.path = path;
  p.save_period_s = 60.0;
  p.source_identity = "sim/imu";
  p.version_of = [](const std::string&) { return std::string("1.0"); };
  return p;
}

constexpr std::int64_t kSecond = 1'000'000'000;

}  // namespace

TEST(StateKeeper, SavesTheNewestCaptureOncePerPeriod) {
  TempDir dir;
  const std::string path = (dir.path() / "state.bin").string();
  StateKeeper keeper(params(path));
  FakeEstimator ekf;
  keeper.capture(EstimatorSet::unguarded(&ekf, "ekf", nullptr, ""));
  keeper.tick(1 * kSecond);
  keeper.tick(30 * kSecond);
  EXPECT_FALSE(std::filesystem::exists(path));  // not before a period has passed
  ekf.bias_x = 0.02;
  keeper.capture(EstimatorSet::unguarded(&ekf, "ekf", nullptr, ""));
  keeper.tick(61 * kSecond);
  ASSERT_EQ(keeper.saves(), 1u);
  StateFile f;
  ASSERT_EQ(read_state_file(path, f), "");
  ASSERT_EQ(f.estimators.size(), 1u);
  EXPECT_EQ(f.estimators[0].plugin, "ekf");
  EXPECT_EQ(f.estimators[0].version, "1.0");
  EXPECT_EQ(f.estimators[0].state.gyro_bias_rad_s[0], 0.02);
  EXPECT_EQ(f.source, "sim/imu");
  keeper.tick(130 * kSecond);
  EXPECT_EQ(keeper.saves(), 1u);  // nothing new captured: nothing written again
}

TEST(StateKeeper, NothingLearntNothingWritten) {
  TempDir dir;
  const std::string path = (dir.path() / "state.bin").string();
  StateKeeper keeper(params(path));
  FakeEstimator ekf;
  ekf.learnt = false;
  keeper.capture(EstimatorSet::unguarded(&ekf, "ekf", nullptr, ""));
  keeper.save_final(EstimatorSet::unguarded(&ekf, "ekf", nullptr, ""));
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(StateKeeper, RestoresEachEstimatorItsOwnEntry) {
  TempDir dir;
  const std::string path = (dir.path() / "state.bin").string();
  {
    StateKeeper keeper(params(path));
    FakeEstimator a, b;
    a.bias_x = 0.011;
    b.bias_x = 0.022;
    keeper.save_final(EstimatorSet::unguarded(&a, "ekf", &b, "complementary"));
  }
  StateKeeper keeper(params(path));
  FakeEstimator a, b;
  EXPECT_EQ(keeper.restore(EstimatorSet::unguarded(&b, "complementary", &a, "ekf")), 2);  // the roles swapped
  EXPECT_EQ(a.imported_bias_x, 0.011);
  EXPECT_EQ(b.imported_bias_x, 0.022);
}

TEST(StateKeeper, RefusesImplausibleValuesWhateverTheChecksum) {
  TempDir dir;
  const std::string path = (dir.path() / "state.bin").string();
  {
    StateKeeper keeper(params(path));
    FakeEstimator a;
    a.bias_x = 3.0;  // rad/s: no gyro has a bias like that
    keeper.save_final(EstimatorSet::unguarded(&a, "ekf", nullptr, ""));
  }
  StateKeeper keeper(params(path));
  FakeEstimator a;
  EXPECT_EQ(keeper.restore(EstimatorSet::unguarded(&a, "ekf", nullptr, "")), 0);
  EXPECT_EQ(a.imported_bias_x, 0.0);
}

TEST(StateKeeper, AFailingSaveKeepsItsErrorAndTheServiceGoesOn) {
  TempDir dir;
  const std::string path = (dir.path() / "no_such_dir" / "state.bin").string();
  StateKeeper keeper(params(path));
  FakeEstimator ekf;
  keeper.save_final(EstimatorSet::unguarded(&ekf, "ekf", nullptr, ""));
  EXPECT_EQ(keeper.saves(), 0u);
  EXPECT_EQ(keeper.save_failures(), 1u);
  EXPECT_NE(keeper.last_error().find("no_such_dir"), std::string::npos) << keeper.last_error();
}

TEST(StateKeeper, DisabledWithoutAPath) {
  StateKeeper keeper(params(""));
  FakeEstimator ekf;
  EXPECT_FALSE(keeper.enabled());
  keeper.capture(EstimatorSet::unguarded(&ekf, "ekf", nullptr, ""));
  keeper.save_final(EstimatorSet::unguarded(&ekf, "ekf", nullptr, ""));
  EXPECT_EQ(keeper.restore(EstimatorSet::unguarded(&ekf, "ekf", nullptr, "")), 0);
  EXPECT_EQ(keeper.saves(), 0u);
}
