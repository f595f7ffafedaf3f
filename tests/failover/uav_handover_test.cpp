// The complementary fallback on a flying multirotor (issue 17, item 4): at a failover it takes
// the primary's heading and gyro biases from a state older than the supervisor's disagreement
// window, and keeps its own tilt. The flight is the `sim` source's multirotor of
// config/sim-uav.toml (its options and the estimators' as that file gives them), run to memory
// first; the runtime's Supervisor then drives the built `ekf` (primary) and `complementary`
// (fallback) plugins over it, cycle by cycle at 100 Hz, and a failover is forced mid-flight.
//
// The motors' field ([2, -1, 4] uT times the thrust ratio at the magnetometer) moves |B| by ~7 %:
// the fallback keeps the Earth-field reference it learnt with the motors off through the
// handover, so that field fails its gate; it then learns the motors' body vector in 2 s from the
// handed heading, its own tilt and that reference (attitude/handover_motor_field.hpp), and the
// compensated field holds the handed heading (at a quarter of the usual heading gain: the learnt
// vector carries the handover's tilt error). How good the fallback can be is then set by the
// primary: as shipped (the INS's motor_field = auto, on for a multirotor) the ekf's own heading
// is ~0.3 deg off on this flight, and the fallback then stays within the issue's 2 deg for 60 s;
// with motor_field = off it is ~2.7 deg off, and the fallback holds that.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "insd/config/validate.hpp"
#include "insd/core/supervisor.hpp"
#include "insd/loader/plugin_loader.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

using namespace insd;
using insd::navmath::rad_to_deg;

namespace {

constexpr std::int64_t kCycleNs = 10'000'000;  // 100 Hz
constexpr double kFailover_s = 40.0;             // mid-flight: the legs, after take-off and the spin
constexpr double kWatch_s = 60.0;                // how long the fallback's heading is watched

// The sim source's records, kept in order.
class CollectingContext final : public SourceContext {
 public:
  bool push(const SensorRecord& r) override {
    records.push_back(r);
    return true;
  }
  void count_malformed(std::uint64_t) override {}
  void advance_watermark(std::int64_t) override {}
  bool stop_requested() const override { return false; }
  bool lockstep() const override { return true; }
  std::uint16_t source_id() const override { return 0; }
  std::int64_t now_ns() const override { return 0; }
  std::vector<SensorRecord> records;
};

toml::table validated(const PluginDescriptor& d, const toml::table& options) {
  std::vector<config::Issue> issues;
  toml::table valid = config::validate(options, d.options, "sim-uav.toml", d.name, issues);
  if (!issues.empty()) throw std::runtime_error(config::format_issues(issues));
  return valid;
}

template <class T>
loader::PluginPtr<T> configured(loader::PluginLoader& loader, const char* name, PluginKind kind,
                                const toml::table& options, const SiteInfo& site) {
  std::string error;
  const PluginDescriptor* d = loader.load(name, kind, error);
  if (d == nullptr) throw std::runtime_error(error);
  auto p = loader::PluginLoader::instantiate<T>(*d);
  const toml::table valid = validated(*d, options);
  const Status st = p->configure(PluginConfig{valid, name, "", site});
  if (!st) throw std::runtime_error(st.message());
  return p;
}

// A primary whose published heading drifts away from what it computes, from `from_ns` on, at
// `rate_rad_s` (a slowly failing filter, too slow for the disagreement test to catch yet).
class DriftingHeading final : public Estimator {
 public:
  explicit DriftingHeading(Estimator& inner) : inner_(inner) {}
  Status configure(const PluginConfig& cfg) override { return inner_.configure(cfg); }
  void on_imu(const ImuSample& s) override { inner_.on_imu(s); }
  void on_mag(const MagSample& s) override { inner_.on_mag(s); }
  void on_gnss(const GnssFix& f) override { inner_.on_gnss(f); }
  void on_baro(const BaroSample& s) override { inner_.on_baro(s); }
  void output(NavState& out) const override {
    inner_.output(out);
    if (from_ns == 0 || out.t_ns <= from_ns) return;
    const double drift_rad = rate_rad_s * static_cast<double>(out.t_ns - from_ns) * 1e-9;
    const Eigen::Quaterniond q =
        (Eigen::Quaterniond(Eigen::AngleAxisd(drift_rad, Eigen::Vector3d::UnitZ())) * navmath::to_eigen(out.q_nb))
            .normalized();
    out.q_nb = navmath::to_array(q);
    out.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
  }
  void reinitialise(const NavState& from) override { inner_.reinitialise(from); }

  std::int64_t from_ns = 0;
  double rate_rad_s = 0.0;

 private:
  Estimator& inner_;
};

struct Flight {
  std::vector<SensorRecord> records;
  toml::table ekf_options, complementary_options;
  SiteInfo site{};
};

// The multirotor of config/sim-uav.toml, flown to memory once for every test here.
const Flight& flight() {
  static const Flight f = [] {
    Flight out;
    const toml::table file = toml::parse_file(INSD_SOURCE_DIR "/config/sim-uav.toml");
    toml::table source = *file["source"][0].as_table();
    for (const char* generic : {"plugin", "name", "ring_capacity"}) source.erase(generic);
    source.insert_or_assign("speed", "max");
    source.insert_or_assign("duration_s", kFailover_s + kWatch_s + 5.0);
    static loader::PluginLoader loader;  // outlives the plugin it loaded
    auto sim = configured<Source>(loader, "sim", PluginKind::kSource, source, SiteInfo{});
    out.site = sim->site_info();
    out.site.vehicle = VehicleKind::kMultirotor;
    CollectingContext ctx;
    const Status st = sim->run(ctx);
    if (!st) throw std::runtime_error(st.message());
    out.records = std::move(ctx.records);
    out.ekf_options = *file["estimator"]["ekf"].as_table();
    out.complementary_options = *file["estimator"]["complementary"].as_table();
    return out;
  }();
  return f;
}

double heading_deg(const Quat& q) { return rad_to_deg(navmath::euler_from_quat(navmath::to_eigen(q))[2]); }
double wrapped_deg(double d) { return std::remainder(d, 360.0); }
// Estimate minus truth, about NED down (deg, +-180).
double heading_error_deg(const Quat& estimate, const Quat& truth) {
  return wrapped_deg(heading_deg(estimate) - heading_deg(truth));
}
double tilt_change_deg(const Quat& a, const Quat& b) {
  const Eigen::Vector3d ea = navmath::euler_from_quat(navmath::to_eigen(a));
  const Eigen::Vector3d eb = navmath::euler_from_quat(navmath::to_eigen(b));
  return rad_to_deg(std::max(std::abs(ea[0] - eb[0]), std::abs(ea[1] - eb[1])));
}

struct Outcome {
  double primary_error_at_failover_deg = 0.0;   // what a copy of its current heading would give
  double primary_error_window_ago_deg = 0.0;    // the primary 2.25 s before the failover
  double fallback_error_before_deg = 0.0;       // the fallback's own heading, just before
  double fallback_error_after_deg = 0.0;        // just after the handover
  double tilt_change_at_handover_deg = 0.0;         // the fallback's roll/pitch across the handover
  std::vector<double> fallback_error_deg;       // every cycle of the kWatch_s after the failover
  int mag_disturbed_cycles = 0;                 // of those, the fallback's field failed its gate
  int switches = 0;
  bool stayed_on_fallback = true;
};

// motor_field: the primary's [estimator.ekf.ins] motor_field ("off", or "auto" as shipped).
Outcome fly(double drift_deg_s, double drift_for_s, const char* motor_field = "off") {
  const Flight& f = flight();
  loader::PluginLoader loader;
  toml::table ekf_options = f.ekf_options;
  toml::table ins;
  if (const toml::table* given = ekf_options["ins"].as_table()) ins = *given;
  ins.insert_or_assign("motor_field", std::string(motor_field));
  ekf_options.insert_or_assign("ins", ins);
  auto ekf = configured<Estimator>(loader, "ekf", PluginKind::kEstimator, ekf_options, f.site);
  auto complementary =
      configured<Estimator>(loader, "complementary", PluginKind::kEstimator, f.complementary_options, f.site);
  DriftingHeading primary(*ekf);
  core::SupervisorParams params;
  params.max_update_ns = std::numeric_limits<double>::infinity();  // sanitizer builds are slow
  params.recovery_s = 1e9;  // stay on the fallback: it is what is watched
  core::Supervisor sup(core::EstimatorSet::unguarded(&primary, "ekf", complementary.get(), "complementary"), params);

  const std::int64_t t0 = f.records.front().t_ns();
  const std::int64_t failover_ns = t0 + static_cast<std::int64_t>(kFailover_s * 1e9);
  const std::int64_t window_ago_ns = failover_ns - static_cast<std::int64_t>((params.disagreement_s + 0.25) * 1e9);
  const std::int64_t end_ns = failover_ns + static_cast<std::int64_t>(kWatch_s * 1e9);
  if (drift_deg_s != 0.0) {
    primary.from_ns = failover_ns - static_cast<std::int64_t>(drift_for_s * 1e9);
    primary.rate_rad_s = navmath::deg_to_rad(drift_deg_s);
  }
  Outcome o;
  Quat truth{1.0, 0.0, 0.0, 0.0};
  bool forced = false;
  std::size_t next = 0;
  for (std::int64_t cycle_end = t0 + kCycleNs; cycle_end <= end_ns && next < f.records.size(); cycle_end += kCycleNs) {
    for (; next < f.records.size() && f.records[next].t_ns() <= cycle_end; ++next) {
      const SensorRecord& r = f.records[next];
      if (r.kind == RecordKind::kImu) sup.on_imu(r.imu);
      if (r.kind == RecordKind::kMag) sup.on_mag(r.mag);
      if (r.kind == RecordKind::kGnss) sup.on_gnss(r.gnss);
      if (r.kind == RecordKind::kBaro) sup.on_baro(r.baro);
      if (r.kind == RecordKind::kTruth) truth = r.truth.q_nb;
    }
    NavState before{};
    complementary->output(before);
    if (!forced && cycle_end >= failover_ns) {
      NavState p{};
      primary.output(p);
      o.primary_error_at_failover_deg = heading_error_deg(p.q_nb, truth);
      o.fallback_error_before_deg = heading_error_deg(before.q_nb, truth);
      sup.force_failover();
    }
    NavState out{}, fb{};
    sup.output(out);
    complementary->output(fb);
    if (cycle_end <= window_ago_ns) {
      NavState p{};
      primary.output(p);
      o.primary_error_window_ago_deg = heading_error_deg(p.q_nb, truth);
    }
    if (!forced && cycle_end >= failover_ns) {
      forced = true;
      o.fallback_error_after_deg = heading_error_deg(fb.q_nb, truth);
      o.tilt_change_at_handover_deg = tilt_change_deg(before.q_nb, fb.q_nb);
    }
    if (forced) {
      o.fallback_error_deg.push_back(heading_error_deg(fb.q_nb, truth));
      if (fb.health & kHealthMagDisturbed) ++o.mag_disturbed_cycles;
      o.stayed_on_fallback = o.stayed_on_fallback && out.active == 1;
    }
  }
  o.switches = sup.failovers();
  return o;
}

double worst_abs(const std::vector<double>& v, double about = 0.0) {
  double w = 0.0;
  for (double x : v) w = std::max(w, std::abs(x - about));
  return w;
}

}  // namespace

// At the failover the fallback takes the primary's heading of before the window (not its own,
// which on this flight is off the other way) and keeps its own tilt; the motor-disturbed field
// fails its gate (the reference it learnt with the motors off is kept), the motors' vector is
// learnt against the handed heading, and the compensated field holds that heading (to within
// what the handed heading has wrong: as the vehicle yaws it shows between -e and +e).
TEST(UavHandover, TheFallbackTakesThePrimarysHeadingOfBeforeTheWindowAndHoldsIt) {
  const Outcome o = fly(0.0, 0.0);
  const double worst = worst_abs(o.fallback_error_deg);
  const double drift = worst_abs(o.fallback_error_deg, o.fallback_error_after_deg);
  const double disturbed = static_cast<double>(o.mag_disturbed_cycles) / static_cast<double>(o.fallback_error_deg.size());
  std::printf("motor_field off: failover at %.0f s: heading error (estimate - truth) of the primary %.2f deg now, "
              "%.2f deg 2.25 s before; the fallback's own %.2f deg; handed over %.2f deg; over the %.0f s after: "
              "worst %.2f deg, at most %.2f deg from the handed heading, field gated out %.0f %% of the cycles; "
              "tilt change at the handover %.3f deg\n",
              kFailover_s, o.primary_error_at_failover_deg, o.primary_error_window_ago_deg,
              o.fallback_error_before_deg, o.fallback_error_after_deg, kWatch_s, worst, drift, 100.0 * disturbed,
              o.tilt_change_at_handover_deg);
  EXPECT_EQ(o.switches, 1);
  EXPECT_TRUE(o.stayed_on_fallback);
  ASSERT_GT(std::abs(o.fallback_error_before_deg - o.primary_error_window_ago_deg), 3.0)
      << "the two estimators agree on this flight: the handover would not show";
  EXPECT_NEAR(o.fallback_error_after_deg, o.primary_error_window_ago_deg, 0.5);  // the primary's heading
  EXPECT_LT(o.tilt_change_at_handover_deg, 0.05);                                    // the fallback's tilt
  // The compensated field passes the gate again (2 s of learning aside).
  EXPECT_LT(disturbed, 0.05);
  // The fallback holds what it was handed: its worst is the handed heading's error plus what the
  // yawing shows of it. 4.48 deg with 4.06 handed (the primary, its motors' field unmodelled in this
  // arm, learns the gyro's z scale from a disturbed heading: it was 2.82 with 2.25 handed before
  // that state). Without the motors' vector the gated-out field left the gyro alone (5.00 deg with
  // 2.25 handed); with the reference re-learnt in flight it followed the motors' field (3.98 deg).
  EXPECT_LT(worst, std::abs(o.fallback_error_after_deg) + 0.7);
}

// With the primary's motor-field compensation on (motor_field = auto, the multirotor's default)
// its heading is right at the failover, and the fallback then stays within the issue's 2 deg of truth for 60 s.
TEST(UavHandover, WithThePrimarysMotorFieldOnTheFallbackStaysWithin2DegFor60s) {
  const Outcome o = fly(0.0, 0.0, "auto");
  const double worst = worst_abs(o.fallback_error_deg);
  std::printf("motor_field auto: heading error of the primary %.2f deg at the failover, %.2f deg 2.25 s before; "
              "handed over %.2f deg; worst over the %.0f s after %.2f deg (issue 17: < 2 deg)\n",
              o.primary_error_at_failover_deg, o.primary_error_window_ago_deg, o.fallback_error_after_deg, kWatch_s,
              worst);
  EXPECT_EQ(o.switches, 1);
  EXPECT_TRUE(o.stayed_on_fallback);
  EXPECT_NEAR(o.fallback_error_after_deg, o.primary_error_window_ago_deg, 0.5);
  EXPECT_LT(o.tilt_change_at_handover_deg, 0.05);
  // 1.26 deg achieved; the issue asks 2. The fallback learns the motors' vector against the handed
  // heading, so as the vehicle yaws it shows up to twice what that heading has wrong (0.62 deg
  // here). 0.55 deg before the primary's motor field became three INS states, which moved the
  // primary's heading at this failover. (Gyro alone after the handover 1.57; the field with the
  // reference re-learnt in flight 4.02.)
  EXPECT_LT(worst, 1.39);
}

// A primary drifting slowly inside the disagreement window hands over none of the drift: the
// fallback's heading after the failover is the one it gets without the drift, to the digit.
TEST(UavHandover, APrimaryDriftingInsideTheWindowDoesNotHandOverItsDrift) {
  // 4 deg/s for the last 1.8 s: 7.2 deg at the failover, inside the 15 deg the disagreement
  // test waits for, and all of it newer than the 2 s window.
  const Outcome steady = fly(0.0, 0.0);
  const Outcome drifting = fly(4.0, 1.8);
  std::printf("drifting primary: heading error %.2f deg at the failover (%.2f without the drift); the "
              "fallback handed over %.2f deg (%.2f without)\n",
              drifting.primary_error_at_failover_deg, steady.primary_error_at_failover_deg,
              drifting.fallback_error_after_deg, steady.fallback_error_after_deg);
  ASSERT_NEAR(drifting.primary_error_at_failover_deg - steady.primary_error_at_failover_deg, 7.2, 0.1);
  EXPECT_EQ(drifting.switches, 1);
  ASSERT_EQ(drifting.fallback_error_deg.size(), steady.fallback_error_deg.size());
  double differ = 0.0;
  for (std::size_t i = 0; i < steady.fallback_error_deg.size(); ++i)
    differ = std::max(differ, std::abs(drifting.fallback_error_deg[i] - steady.fallback_error_deg[i]));
  EXPECT_LT(differ, 0.01);
}
