// Failover with the real estimators. The built `ekf` plugin is the primary and the built
// `complementary` plugin the fallback, both loaded through the runtime's loader and run by the
// runtime's Supervisor on synthetic IMU/magnetometer data (the seed's chips, tests/attitude). A
// fault is injected into the primary's input only, from 20 s to 40 s of a 75 s run in which the
// body keeps turning; each test asserts the switch and its reason, the continuity of the
// published attitude, the primary re-initialised from the fallback, and its return after the
// recovery period.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "insd/config/validate.hpp"
#include "insd/core/supervisor.hpp"
#include "insd/loader/plugin_loader.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic_imu.hpp"

using namespace insd;
using insd::navmath::angle_between;
using insd::navmath::rad_to_deg;
using insd::navmath::to_eigen;

namespace {

enum class Fault { kNone, kNanGyro, kOverflowGyro, kStuckGyro, kGyroScale, kAccelLost };

// The primary's input path with a fault in it (the fallback reads the clean samples).
class FaultyInput final : public Estimator {
 public:
  explicit FaultyInput(Estimator& inner) : inner_(inner) {}
  Status configure(const PluginConfig& cfg) override { return inner_.configure(cfg); }
  void on_imu(const ImuSample& clean) override {
    ImuSample s = clean;
    if (!active) {
      stuck_ = clean.gyro_rad_s;
    } else if (fault == Fault::kNanGyro) {
      s.gyro_rad_s[0] = std::numeric_limits<double>::quiet_NaN();
    } else if (fault == Fault::kOverflowGyro) {
      s.gyro_rad_s = {1e300, -1e300, 1e300};  // finite but absurd: a corrupted word
    } else if (fault == Fault::kStuckGyro) {
      s.gyro_rad_s = stuck_;  // the last good reading, held while the body turns
    } else if (fault == Fault::kGyroScale) {
      for (double& w : s.gyro_rad_s) w *= 1.4;  // a wrong full-scale range setting
    } else if (fault == Fault::kAccelLost) {
      s.flags = static_cast<std::uint16_t>(s.flags & ~kImuAccelValid);
    }
    inner_.on_imu(s);
  }
  void on_mag(const MagSample& s) override { inner_.on_mag(s); }
  void on_gnss(const GnssFix& f) override { inner_.on_gnss(f); }
  void output(NavState& out) const override { inner_.output(out); }
  void reinitialise(const NavState& from) override {
    inner_.reinitialise(from);
    ++reinitialised;
    NavState now{};
    inner_.output(now);
    reinit_offset_deg = std::max(reinit_offset_deg, rad_to_deg(angle_between(to_eigen(now.q_nb), to_eigen(from.q_nb))));
  }

  Fault fault = Fault::kNone;
  bool active = false;
  int reinitialised = 0;
  double reinit_offset_deg = 0.0;  // largest primary-vs-fallback angle right after a re-initialisation

 private:
  Estimator& inner_;
  Vec3 stuck_{};
};

// One estimator plugin, loaded and configured with `options` (TOML text; defaults filled in).
struct Plugin {
  loader::PluginPtr<Estimator> estimator;
  Plugin(loader::PluginLoader& loader, const char* name, const std::string& options) {
    std::string error;
    const PluginDescriptor* d = loader.load(name, PluginKind::kEstimator, error);
    if (d == nullptr) throw std::runtime_error(error);
    estimator = loader::PluginLoader::instantiate<Estimator>(*d);
    std::vector<config::Issue> issues;
    const toml::table parsed = toml::parse(options);
    const toml::table valid = config::validate(parsed, d->options, "test", name, issues);
    if (!issues.empty()) throw std::runtime_error(config::format_issues(issues));
    const Status st = estimator->configure(PluginConfig{valid, name, "", SiteInfo{}});
    if (!st) throw std::runtime_error(st.message());
  }
};

struct Outcome {
  int first_switch_cycle = -1;  // cycle index of the first switch to the fallback
  FailoverReason first_reason = FailoverReason::kNone;
  double disagreement_at_switch_deg = 0.0;  // primary vs fallback just before the switch
  // Continuity at the switches: in the 20 cycles after each switch, the published step beyond the
  // body's own rotation, less the blend's share of the jump between the two estimates (worst).
  double max_switch_excess_deg = -1.0;
  int switches_checked = 0;
  NavState last{};
  int switches_before_fault = 0;
};

constexpr double kRate_hz = 100.0;
constexpr double kFaultStart_s = 20.0;
constexpr double kFaultEnd_s = 40.0;
constexpr double kRun_s = 75.0;

// Body rates (body FRD): 10 s at rest to align and learn the bias, then a slow weave in all
// three axes (roll/pitch within ~25 deg, heading swinging about 100 deg).
Eigen::Vector3d weave_rad_s(double t_s) {
  if (t_s < 10.0) return Eigen::Vector3d::Zero();
  const double u = t_s - 10.0;
  const double two_pi = 2.0 * M_PI;
  return {0.5 * std::sin(two_pi * 0.2 * u), 0.4 * std::sin(two_pi * 0.13 * u), 0.6 * std::sin(two_pi * 0.05 * u)};
}

class Failover : public ::testing::Test {
 protected:
  Outcome run(const std::string& ekf_options, Fault fault, double fault_end_s = kFaultEnd_s) {
    Plugin primary(loader_, "ekf", "position_model = \"none\"\n" + ekf_options);
    Plugin fallback(loader_, "complementary", "");
    FaultyInput faulty(*primary.estimator);
    faulty.fault = fault;
    core::SupervisorParams params;
    params.max_update_ns = std::numeric_limits<double>::infinity();  // sanitizer builds are slow
    core::Supervisor sup(core::EstimatorSet::unguarded(&faulty, "ekf", fallback.estimator.get(), "complementary"), params);

    attitude::testing::SyntheticImu sim(attitude::testing::seed_chips(), Eigen::Quaterniond::Identity());
    Outcome o;
    Eigen::Quaterniond prev_pub = Eigen::Quaterniond::Identity();
    Eigen::Quaterniond prev_true = sim.q_nb();
    NavState p{}, f{};
    std::uint16_t failovers = 0;
    double blend_share_deg = 0.0;
    int window = 0;
    const int n = static_cast<int>(kRun_s * kRate_hz);
    for (int k = 0; k < n; ++k) {
      const double t_s = static_cast<double>(k) / kRate_hz;
      faulty.active = t_s >= kFaultStart_s && t_s < fault_end_s;
      ImuSample imu;
      MagSample mag;
      sim.step(weave_rad_s(t_s), imu, mag);
      sup.on_imu(imu);
      sup.on_mag(mag);
      faulty.output(p);
      fallback.estimator->output(f);
      NavState out{};
      sup.output(out);
      const Eigen::Quaterniond pub = to_eigen(out.q_nb);
      if (out.failovers != failovers) {
        // The jump the blend spreads over blend_s: a hundredth of it per 10 ms cycle.
        failovers = out.failovers;
        blend_share_deg = rad_to_deg(angle_between(to_eigen(p.q_nb), to_eigen(f.q_nb))) / (params.blend_s * kRate_hz);
        window = 20;
        ++o.switches_checked;
      }
      if (k > 0 && window > 0) {
        --window;
        const double step = rad_to_deg(angle_between(pub, prev_pub));
        const double body = rad_to_deg(angle_between(sim.q_nb(), prev_true));
        o.max_switch_excess_deg = std::max(o.max_switch_excess_deg, step - body - blend_share_deg);
      }
      if (out.active == 1 && o.first_switch_cycle < 0) {
        o.first_switch_cycle = k;
        o.first_reason = static_cast<FailoverReason>(out.failover_reason);
        o.disagreement_at_switch_deg = rad_to_deg(angle_between(to_eigen(p.q_nb), to_eigen(f.q_nb)));
      }
      if (t_s < kFaultStart_s) o.switches_before_fault = out.failovers;
      prev_pub = pub;
      prev_true = sim.q_nb();
      o.last = out;
    }
    reinitialised_ = faulty.reinitialised;
    reinit_offset_deg_ = faulty.reinit_offset_deg;
    return o;
  }

  // The common verdict: healthy before the fault, out with `why` within `within_s` of its start,
  // continuous output, re-initialised from the fallback, back after the fault and recovery_s.
  void expect_failover_and_recovery(const char* label, const Outcome& o, FailoverReason why, double within_s) {
    std::printf("%s: switch after %.2f s (reason %d), %.1f deg apart, continuity excess %.3f deg\n", label,
                o.first_switch_cycle / kRate_hz - kFaultStart_s, static_cast<int>(o.first_reason),
                o.disagreement_at_switch_deg, o.max_switch_excess_deg);
    EXPECT_EQ(o.switches_before_fault, 0) << "the real estimators must agree while healthy";
    ASSERT_GE(o.first_switch_cycle, 0) << "no switch to the fallback";
    const double switch_s = o.first_switch_cycle / kRate_hz;
    EXPECT_GE(switch_s, kFaultStart_s);
    EXPECT_LT(switch_s, kFaultStart_s + within_s);
    EXPECT_EQ(o.first_reason, why);
    // Continuity: each switch spreads the jump between the two estimates over the blend (1 s,
    // 100 cycles), so no cycle after it moves the published attitude beyond the body's own
    // rotation by more than a hundredth of the jump (plus 0.25 deg for the filters' own
    // corrections: the covariance case's primary, tuned for a very noisy gyro, corrects hard),
    // where it would otherwise move by all of it (30 to 75 deg here).
    EXPECT_EQ(o.switches_checked, 2);  // out, and back
    EXPECT_LT(o.max_switch_excess_deg, 0.25) << o.disagreement_at_switch_deg << " deg apart at the switch";
    EXPECT_GE(reinitialised_, 1);
    EXPECT_LT(reinit_offset_deg_, 0.01) << "re-initialised from the fallback's attitude";
    EXPECT_EQ(o.last.active, 0) << "the primary did not take over again";
    EXPECT_EQ(o.last.failover_reason, static_cast<int>(FailoverReason::kRecovered));
    EXPECT_STREQ(o.last.estimator, "ekf");
  }

  loader::PluginLoader loader_;
  int reinitialised_ = 0;
  double reinit_offset_deg_ = 0.0;
};

TEST_F(Failover, RealEstimatorsAgreeWithoutAFault) {
  const Outcome o = run("", Fault::kNone);
  EXPECT_EQ(o.first_switch_cycle, -1);
  EXPECT_EQ(o.last.failovers, 0);
  EXPECT_STREQ(o.last.estimator, "ekf");
}

TEST_F(Failover, StuckGyroSwitchesToTheFallbackAndRecovers) {
  // The only symptom of a gyro that holds its last reading is that the body turns without it.
  expect_failover_and_recovery("stuck gyro", run("", Fault::kStuckGyro), FailoverReason::kDisagreement, 6.0);
}

TEST_F(Failover, WrongGyroScaleDivergesSwitchesAndRecovers) {
  expect_failover_and_recovery("gyro scale", run("", Fault::kGyroScale), FailoverReason::kDisagreement, 10.0);
}

// The ekf drops each NaN sample (counted as bad input, never propagated): its attitude stands
// still while the body turns, and it is the disagreement that takes it out.
TEST_F(Failover, PersistentNanGyroSwitchesAndRecovers) {
  expect_failover_and_recovery("nan gyro", run("", Fault::kNanGyro), FailoverReason::kDisagreement, 6.0);
}

// A short burst of bad samples is dropped by the primary and is no reason to switch.
TEST_F(Failover, ABurstOfNanGyroSamplesIsDroppedWithoutASwitch) {
  const Outcome o = run("", Fault::kNanGyro, kFaultStart_s + 0.1);
  EXPECT_EQ(o.first_switch_cycle, -1);
  EXPECT_EQ(o.last.failovers, 0);
  EXPECT_TRUE(std::isfinite(o.last.q_nb[0]));
}

// A finite but absurd rate overflows the propagation: the filter catches its non-finite state,
// re-aligns and reports a numerical fault, which takes it out on the same cycle.
TEST_F(Failover, OverflowingGyroCorruptsTheStateAndSwitchesAsNonFinite) {
  expect_failover_and_recovery("overflow gyro", run("", Fault::kOverflowGyro), FailoverReason::kNonFinite, 0.05);
}

// Covariance blow-up: the primary's accelerometer stops answering (samples arrive marked
// invalid), so nothing holds its tilt and its variance grows at the gyro's noise. The primary is
// tuned for a very noisy gyro (0.3 rad/s/sqrt(Hz)) so that the growth to its bound takes seconds
// rather than hours; its attitude itself stays good, only the covariance says it no longer knows.
TEST_F(Failover, CovarianceBlowUpWithoutTheAccelerometerSwitchesAndRecovers) {
  expect_failover_and_recovery("accel lost", run("gyro_noise_rad_s_rthz = 0.3", Fault::kAccelLost),
                               FailoverReason::kCovariance, 15.0);
}

}  // namespace

// The ekf's attitude validity: levelled from its first accelerometer sample, the tilt is declared
// valid only once an update has seen gravity alone. At rest that is the second sample; a body
// accelerating from its first sample (4.5 m/s^2 forward: every update down-weighted) has a tilt
// 25 deg off and must not call it valid until the acceleration stops.
class EkfValidity : public ::testing::Test {
 protected:
  // Runs `seconds` of samples with forward specific force `accel_x_m_s2` (level body, FRD) and
  // returns the cycle (100 Hz) at which the attitude became valid, or -1.
  int first_valid_cycle(double accel_x_m_s2, double seconds, double then_rest_s) {
    Plugin ekf(loader_, "ekf", "position_model = \"none\"\n");
    const int n = static_cast<int>((seconds + then_rest_s) * kRate_hz);
    for (int i = 0; i < n; ++i) {
      ImuSample s{};
      s.t_ns = static_cast<std::int64_t>(i) * 10'000'000;
      s.flags = kImuGyroValid | kImuAccelValid;
      const bool accelerating = i < static_cast<int>(seconds * kRate_hz);
      s.accel_m_s2 = {accelerating ? accel_x_m_s2 : 0.0, 0.0, -9.80665};
      ekf.estimator->on_imu(s);
      NavState out{};
      ekf.estimator->output(out);
      if (out.validity & kNavAttitudeValid) return i;
    }
    return -1;
  }
  loader::PluginLoader loader_;
};

TEST_F(EkfValidity, AtRestTheAttitudeIsValidAtOnce) { EXPECT_LE(first_valid_cycle(0.0, 1.0, 0.0), 2); }

TEST_F(EkfValidity, LevelledWhileAcceleratingItIsNotValidUntilGravityIsSeenAlone) {
  // 2 s accelerating, then at rest: valid only after the acceleration ends.
  const int first = first_valid_cycle(4.5, 2.0, 1.0);
  EXPECT_GE(first, 200);
  EXPECT_LE(first, 300) << "gravity alone was seen after 2 s";
}
