// The attitude adapter (plugins/common: estimator_kit::AttitudeEstimator<Core>) over the real
// cores: what every attitude estimator plugin inherits from it, checked once here.
#include "insd/estimator_kit/attitude_estimator.hpp"

#include <cstring>

#include <gtest/gtest.h>

#include "insd/attitude/complementary_filter.hpp"
#include "insd/attitude/mekf.hpp"
#include "synthetic_imu.hpp"

namespace {

using insd::attitude::ComplementaryFilter;
using insd::attitude::Mekf;
using insd::attitude::testing::SensorModel;
using insd::attitude::testing::SyntheticImu;
using insd::estimator_kit::AttitudeEstimator;
using insd::estimator_kit::AttitudeSettings;

// A plugin in the shape docs/adding-an-estimator.md gives, with the core built in code.
template <class Core>
class Adapted final : public AttitudeEstimator<Core> {
 public:
  explicit Adapted(bool valid_after_gravity_alone, const Eigen::Vector3d& site_field = Eigen::Vector3d::Constant(insd::kNaN)) {
    Core core;
    if constexpr (requires { core.set_site_field(site_field); }) core.set_site_field(site_field);
    this->setup(std::move(core), AttitudeSettings{.name = "adapted", .nominal_dt_s = 0.01,
                                                  .valid_after_gravity_alone = valid_after_gravity_alone});
  }
  insd::Status configure(const insd::PluginConfig&) override { return insd::Status::ok(); }
};

// `seconds` of samples at rest, level, 100 Hz; the magnetometer only while `with_mag`.
template <class E>
void feed(E& e, SyntheticImu& imu, double seconds, bool with_mag = true) {
  insd::ImuSample s;
  insd::MagSample m;
  for (int i = 0; i < static_cast<int>(seconds * 100.0); ++i) {
    imu.step(Eigen::Vector3d::Zero(), s, m);
    e.on_imu(s);
    if (with_mag) e.on_mag(m);
  }
}

insd::NavState output_of(const insd::Estimator& e) {
  insd::NavState out;
  e.output(out);
  return out;
}

}  // namespace

TEST(AttitudeAdapter, NamesTheEstimatorAndDeclaresAttitudeAndHeadingOnceTheCoreHasThem) {
  Adapted<ComplementaryFilter> e(false);
  EXPECT_EQ(output_of(e).validity, 0U);  // nothing seen yet
  EXPECT_NE(output_of(e).health & insd::kHealthInitialising, 0U);
  // Not aligned yet: it waits for gravity (ABI 6's alignment fields).
  EXPECT_EQ(output_of(e).alignment, static_cast<std::uint8_t>(insd::AlignmentKind::kNone));
  EXPECT_EQ(output_of(e).alignment_wait, insd::kAlignWaitGravity);
  SyntheticImu imu(SensorModel{}, Eigen::Quaterniond::Identity());
  feed(e, imu, 3.0);
  const insd::NavState out = output_of(e);
  EXPECT_EQ(out.alignment, static_cast<std::uint8_t>(insd::AlignmentKind::kAttitudeOnly));
  EXPECT_EQ(out.alignment_wait, 0);
  EXPECT_EQ(std::strncmp(out.estimator, "adapted", sizeof out.estimator), 0);
  EXPECT_NE(out.validity & insd::kNavAttitudeValid, 0U);
  EXPECT_NE(out.validity & insd::kNavHeadingValid, 0U);
  EXPECT_EQ(out.health & (insd::kHealthInitialising | insd::kHealthNoMag), 0U);
  EXPECT_GT(out.t_ns, 0);
  // A core without a covariance says so.
  EXPECT_TRUE(std::isnan(out.att_var_rad2[0]));
  EXPECT_TRUE(std::isnan(out.accel_test_ratio));
}

TEST(AttitudeAdapter, HeadingIsFreeRunningOneSecondAfterTheLastMagnetometerSample) {
  Adapted<ComplementaryFilter> e(false);
  SyntheticImu imu(SensorModel{}, Eigen::Quaterniond::Identity());
  feed(e, imu, 3.0);
  feed(e, imu, 0.9, false);
  EXPECT_NE(output_of(e).validity & insd::kNavHeadingValid, 0U);  // 0.9 s: still fresh
  feed(e, imu, 0.2, false);
  const insd::NavState out = output_of(e);
  EXPECT_EQ(out.validity & insd::kNavHeadingValid, 0U);
  EXPECT_NE(out.health & insd::kHealthNoMag, 0U);
  EXPECT_NE(out.validity & insd::kNavAttitudeValid, 0U);  // tilt is unaffected
}

TEST(AttitudeAdapter, SamplesWithoutAValidGyroOrWithABadStampAreDropped) {
  Adapted<ComplementaryFilter> e(false);
  SyntheticImu imu(SensorModel{}, Eigen::Quaterniond::Identity());
  feed(e, imu, 1.0);
  const std::int64_t t_ns = output_of(e).t_ns;
  insd::ImuSample s;
  insd::MagSample m;
  imu.step(Eigen::Vector3d::Zero(), s, m);
  s.flags = insd::kImuAccelValid;  // no gyro
  e.on_imu(s);
  EXPECT_EQ(output_of(e).t_ns, t_ns);
  s.flags = insd::kImuGyroValid | insd::kImuAccelValid;
  s.t_ns = t_ns - 1'000'000;  // behind the stream
  e.on_imu(s);
  EXPECT_EQ(output_of(e).t_ns, t_ns);
}

TEST(AttitudeAdapter, GravityAloneRuleHoldsValidityUntilAnUndisturbedUpdateOrAVouchingTakeover) {
  Adapted<Mekf> e(true);
  insd::NavState out;
  e.output_attitude(out, false);
  EXPECT_EQ(out.validity, 0U);
  SyntheticImu imu(SensorModel{}, Eigen::Quaterniond::Identity());
  feed(e, imu, 2.0);
  e.output_attitude(out, false);
  EXPECT_NE(out.validity & insd::kNavAttitudeValid, 0U);
  EXPECT_FALSE(std::isnan(out.accel_test_ratio));  // the EKF's health carries test ratios

  // Taken over from an estimate that was not declared valid: not valid until levelled again,
  // unless another filter of the plugin vouches for it.
  insd::NavState from = out;
  from.validity = 0;
  e.reinitialise(from);
  e.output_attitude(out, false);
  EXPECT_EQ(out.validity & insd::kNavAttitudeValid, 0U);
  e.output_attitude(out, true);
  EXPECT_NE(out.validity & insd::kNavAttitudeValid, 0U);
  from.validity = insd::kNavAttitudeValid;
  e.reinitialise(from);
  e.output_attitude(out, false);
  EXPECT_NE(out.validity & insd::kNavAttitudeValid, 0U);
}

TEST(AttitudeAdapter, ExportsTheGyroBiasAndALearntFieldAndImportsThemIntoAFreshCore) {
  SensorModel model;
  model.gyro_bias_rad_s = Eigen::Vector3d(0.01, -0.02, 0.005);
  Adapted<ComplementaryFilter> e(false);
  insd::EstimatorState saved;
  EXPECT_FALSE(e.export_state(saved));  // nothing learnt yet
  SyntheticImu imu(model, Eigen::Quaterniond::Identity());
  feed(e, imu, 20.0);
  ASSERT_TRUE(e.export_state(saved));
  EXPECT_NE(saved.valid & insd::kStateGyroBias, 0U);
  EXPECT_NE(saved.valid & insd::kStateMagReference, 0U);
  EXPECT_NEAR(saved.gyro_bias_rad_s[1], -0.02, 0.005);

  Adapted<ComplementaryFilter> next(false);
  ASSERT_TRUE(next.import_state(saved));
  EXPECT_EQ(next.core().state().gyro_bias_rad_s.y(), saved.gyro_bias_rad_s[1]);
  EXPECT_TRUE(next.core().state().mag_gate.valid);
  insd::EstimatorState again;
  EXPECT_TRUE(next.export_state(again));  // imported: worth saving from the start
  EXPECT_EQ(again.gyro_bias_rad_s, saved.gyro_bias_rad_s);
}

TEST(AttitudeAdapter, ASiteFieldIsNeitherExportedNorOverwrittenByAnImport) {
  const Eigen::Vector3d field{20.0, 0.0, 45.0};
  Adapted<Mekf> e(true, field);
  SyntheticImu imu(SensorModel{}, Eigen::Quaterniond::Identity());
  feed(e, imu, 5.0);
  insd::EstimatorState saved;
  ASSERT_TRUE(e.export_state(saved));
  EXPECT_EQ(saved.valid & insd::kStateMagReference, 0U);
  const double norm_uT = e.core().state().mag_gate.ref_norm_uT;
  saved.valid |= insd::kStateMagReference;
  saved.mag_ref_norm_uT = 2.0 * norm_uT;
  ASSERT_TRUE(e.import_state(saved));
  EXPECT_EQ(e.core().state().mag_gate.ref_norm_uT, norm_uT);
}
