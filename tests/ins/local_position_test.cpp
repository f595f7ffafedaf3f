// The local position and the receiver's wander, through the simulator (plugins/sim): the seed
// robot's GPS error is a Gauss-Markov process (sigma 1.5 m, tau 60 s) as a real receiver's, and
// the sim declares it in its SiteInfo. At rest for 10 minutes the local position stands still
// while the receiver wanders by metres; a 1 m drive from rest to rest measures 1 m on it; the
// absolute position with the wander modelled is no worse than with a white receiver; the local
// position never jumps, also not at a failover.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/ins/error_state.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/local_position.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "sim_fixture.hpp"

namespace insd::ins {
namespace {

namespace wgs84 = navmath::wgs84;
using Eigen::Vector3d;

struct Sample {
  double t_s = 0.0;
  Vector3d odom = Vector3d::Zero(), p_est = Vector3d::Zero(), p_true = Vector3d::Zero();
  bool moving = false;
};

struct SimRun {
  std::vector<Sample> samples;
  double gps_wander_max_m = 0.0;  // horizontal extent of the raw fixes' error (max - min per axis)
  double gps_rmse_m = 0.0;        // raw fixes, horizontal
  double max_odom_step_m = 0.0;   // largest change of the local position between two outputs
  StateMat p_end = StateMat::Zero();
};

// The seed robot's receiver; its magnetometer calibrated (the heading is not what is tested here).
constexpr const char* kGps =
    "gps_pos_noise_m = 1.5\ngps_pos_corr_time_s = 60.0\nrandom_seed = 7\n"
    "mag_hard_iron_uT = [0.0, 0.0, 0.0]\nmag_soft_iron = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n";

std::vector<SensorRecord> simulate(const std::string& course, double duration_s) {
  return sim::testing::run_max(std::string(kGps) + course + "duration_s = " +
                               std::to_string(duration_s) + "\n");
}

SiteInfo site_of_sim(const std::string& course) {
  sim::SimSource sim;
  EXPECT_TRUE(sim::testing::configure(sim, std::string(kGps) + course).is_ok());
  return sim.site_info();
}

// `failover_at_s`: reinitialise the INS there from its own output shifted 10 m north (as the
// supervisor does from the fallback's state), the local position must not follow.
SimRun run(const std::vector<SensorRecord>& records, const SiteInfo& site, const std::string& options,
        double failover_at_s = -1.0) {
  InsParams p{};
  EXPECT_TRUE(load_ins_params(toml::parse(options), VehicleKind::kGround, p).is_ok());
  InsEstimator ins;
  ins.configure(p, site);
  SimRun out;
  const wgs84::Geodetic origin{navmath::deg_to_rad(-0.2105), navmath::deg_to_rad(-78.4889), 2850.0};
  Vector3d lo = Vector3d::Constant(1e9), hi = Vector3d::Constant(-1e9);
  Vector3d last_true = Vector3d::Zero();
  double gps_sq = 0.0;
  int fixes = 0;
  bool failed_over = false, have_last = false;
  Vector3d last_odom = Vector3d::Zero();
  const std::int64_t t0 = records.front().imu.t_ns;
  NavState nav{};
  for (const SensorRecord& r : records) {
    switch (r.kind) {
      case RecordKind::kImu: ins.on_imu(r.imu); break;
      case RecordKind::kMag: ins.on_mag(r.mag); break;
      case RecordKind::kGnss: {
        ins.on_gnss(r.gnss);
        const Vector3d e = wgs84::ned_from_geodetic(
                               origin, {navmath::deg_to_rad(r.gnss.lat_deg),
                                        navmath::deg_to_rad(r.gnss.lon_deg), r.gnss.alt_hae_m}) -
                           last_true;
        if (fixes > 0) {
          lo = lo.cwiseMin(e);
          hi = hi.cwiseMax(e);
          gps_sq += e.head<2>().squaredNorm();
        }
        ++fixes;
        break;
      }
      case RecordKind::kTruth: {
        last_true = navmath::to_eigen(r.truth.p_ned_m);
        const double t_s = static_cast<double>(r.truth.t_ns - t0) * 1e-9;
        if (!failed_over && failover_at_s > 0.0 && t_s >= failover_at_s) {
          ins.output(nav);
          NavState from = nav;
          from.lat_deg += 10.0 / 111'000.0;  // 10 m north
          ins.reinitialise(from);
          failed_over = true;
        }
        ins.output(nav);
        if ((nav.validity & kNavPositionValid) == 0 || !std::isfinite(nav.odom_ned_m[0])) break;
        Sample s;
        s.t_s = t_s;
        s.odom = navmath::to_eigen(nav.odom_ned_m);
        s.p_est = navmath::to_eigen(nav.p_ned_m);
        s.p_true = last_true;
        s.moving = navmath::to_eigen(r.truth.v_ned_m_s).norm() > 1e-3;
        if (have_last) out.max_odom_step_m = std::max(out.max_odom_step_m, (s.odom - last_odom).norm());
        last_odom = s.odom;
        have_last = true;
        out.samples.push_back(s);
        break;
      }
      default: break;
    }
  }
  out.gps_wander_max_m = (hi - lo).head<2>().maxCoeff();
  out.gps_rmse_m = std::sqrt(gps_sq / std::max(1, fixes - 1));
  out.p_end = ins.filter().p;
  return out;
}

double horizontal_rmse_m(const SimRun& r, double from_s) {
  double sq = 0.0;
  int n = 0;
  for (const Sample& s : r.samples) {
    if (s.t_s < from_s) continue;
    // Both from the origin: the estimator's (its first fix) is the sim's here.
    sq += (s.p_est - s.p_true).head<2>().squaredNorm();
    ++n;
  }
  return std::sqrt(sq / std::max(1, n));
}

constexpr const char* kStatic = "course = [{kind = \"stop\", duration_s = 600.0}]\n";
// 30 s at rest, 2 s at 0.5 m/s (1 s ramps up and down): about 1 m, then 30 s at rest.
constexpr const char* kOneMetre =
    "course = [{kind = \"stop\", duration_s = 30.0}, {kind = \"straight\", duration_s = 2.0, "
    "speed_m_s = 0.5}, {kind = \"stop\", duration_s = 30.0}]\n";

TEST(GnssWander, TheSimDeclaresItsReceiversGaussMarkovError) {
  const SiteInfo site = site_of_sim(kStatic);
  EXPECT_DOUBLE_EQ(site.gnss_error_tau_s, 60.0);
  EXPECT_DOUBLE_EQ(site.gnss_error_sigma_m, 1.5);
  // A white simulated receiver says nothing (the estimator's default: white).
  sim::SimSource white;
  ASSERT_TRUE(sim::testing::configure(white, "gps_pos_corr_time_s = 0.0\n").is_ok());
  EXPECT_TRUE(std::isnan(white.site_info().gnss_error_tau_s));
}

TEST(LocalPosition, StandsStillForTenMinutesWhileTheReceiverWanders) {
  const std::vector<SensorRecord> rec = simulate(kStatic, 600.0);
  const SimRun r = run(rec, site_of_sim(kStatic), "");
  ASSERT_GT(r.samples.size(), 1000u);
  double moved = 0.0, abs_moved = 0.0;
  const Sample& first = r.samples.front();
  for (const Sample& s : r.samples) {
    moved = std::max(moved, (s.odom - first.odom).norm());
    abs_moved = std::max(abs_moved, (s.p_est - first.p_est).head<2>().norm());
  }
  std::printf("static 600 s: local position moved %.4f m; absolute %.3f m; raw GPS wander %.2f m "
              "(horizontal extent), RMSE %.2f m\n", moved, abs_moved, r.gps_wander_max_m, r.gps_rmse_m);
  EXPECT_GT(r.gps_wander_max_m, 2.0);  // the receiver wanders by metres
  EXPECT_LT(moved, 0.10);
}

TEST(LocalPosition, AOneMetreDriveFromRestToRestMeasuresOneMetre) {
  const std::vector<SensorRecord> rec = simulate(kOneMetre, 62.0);
  const SimRun r = run(rec, site_of_sim(kOneMetre), "");
  ASSERT_GT(r.samples.size(), 100u);
  // The first and the last rest: the samples before the first motion and after the last.
  std::size_t first_move = 0, last_move = 0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    if (!r.samples[i].moving) continue;
    if (first_move == 0) first_move = i;
    last_move = i;
  }
  ASSERT_GT(first_move, 0u);
  ASSERT_LT(last_move + 1, r.samples.size());
  const Sample& a = r.samples[first_move - 1];
  const Sample& b = r.samples.back();
  const double truth = (b.p_true - a.p_true).norm();
  const double local = (b.odom - a.odom).norm();
  const double local_err = (b.odom - a.odom - (b.p_true - a.p_true)).norm();
  const double absolute = (b.p_est - a.p_est).norm();
  std::printf("1 m drive: true %.4f m, local %.4f m (error %.4f m), absolute %.3f m\n", truth, local,
              local_err, absolute);
  EXPECT_NEAR(truth, 1.0, 0.1);
  // The length is the local position's own (the velocity it integrates, held at the rests).
  EXPECT_NEAR(local, truth, 0.05);
  // Held 15 % above what is achieved: 0.0209 m (0.0159 m before the velocity carried a heading
  // error times a tilt error, add_heading_tilt_noise: its heading and north tilt are correlated
  // at the start, and the term counts that; the service's seed tables kept their figures), with
  // the rest bridge (the motion measured by the
  // strapdown between its two rests; 0.042 m before, most of it sideways from the heading, and
  // 0.073 m while the pull towards the absolute position dragged it 2 % of the receiver's wander
  // and the local position integrated the velocity a stop leaves).
  EXPECT_LT(local_err, 0.024);
}

TEST(GnssWander, ModelledTheAbsolutePositionIsNoWorseThanWhite) {
  const std::vector<SensorRecord> rec = simulate(kStatic, 300.0);  // 5 of its 10 minutes
  const SiteInfo site = site_of_sim(kStatic);
  const SimRun gm = run(rec, site, "");
  const SimRun white = run(rec, site, "gnss_error_tau_s = 0.0\n");
  const double e_gm = horizontal_rmse_m(gm, 0.0), e_white = horizontal_rmse_m(white, 0.0);
  std::printf("static 300 s horizontal RMSE: Gauss-Markov %.3f m, white %.3f m, raw GPS %.3f m\n",
              e_gm, e_white, gm.gps_rmse_m);
  EXPECT_LT(e_gm, e_white);
}

TEST(GnssWander, OnATourModelledIsBetterThanWhite) {
  // The sim's looped default course (1.5 m/s, turns, slopes, stops) for 300 s. Against the raw
  // GPS (printed) the figure depends on the white part the filter assumes (gnss_uere_m x HDOP =
  // 6.6 m here, where the simulated receiver has none): not asserted.
  const std::vector<SensorRecord> rec = simulate("", 300.0);
  const SiteInfo site = site_of_sim("");
  const SimRun gm = run(rec, site, "");
  const SimRun white = run(rec, site, "gnss_error_tau_s = 0.0\n");
  const double e_gm = horizontal_rmse_m(gm, 0.0), e_white = horizontal_rmse_m(white, 0.0);
  std::printf("tour 300 s horizontal RMSE: Gauss-Markov %.3f m, white %.3f m, raw GPS %.3f m\n", e_gm,
              e_white, gm.gps_rmse_m);
  EXPECT_LT(e_gm, e_white);
}

TEST(GnssWander, AWhiteReceiverLeavesTheWanderStatesExactlyInert) {
  const std::vector<SensorRecord> rec = simulate(kOneMetre, 62.0);
  SiteInfo site = site_of_sim(kOneMetre);
  site.gnss_error_tau_s = site.gnss_error_sigma_m = std::nan("");
  const SimRun r = run(rec, site, "");
  EXPECT_TRUE((r.p_end.block<3, kStates>(kGnssError, 0).array() == 0.0).all());
  EXPECT_TRUE((r.p_end.block<kStates, 3>(0, kGnssError).array() == 0.0).all());
  // And modelled, they are live.
  const SimRun gm = run(rec, site_of_sim(kOneMetre), "");
  EXPECT_GT(gm.p_end(kGnssError, kGnssError), 0.1);
}

TEST(LocalPosition, NeverJumpsAlsoNotAtAFailover) {
  const std::vector<SensorRecord> rec = simulate(kOneMetre, 62.0);
  const SimRun r = run(rec, site_of_sim(kOneMetre), "", 45.0);
  ASSERT_GT(r.samples.size(), 100u);
  // Truth at 100 Hz, 0.5 m/s at most: 5 mm per sample; the absolute position jumped 10 m.
  EXPECT_LT(r.max_odom_step_m, 0.01);
  const Sample& b = r.samples.back();
  EXPECT_GT((b.p_est - b.p_true).head<2>().norm(), 2.0);  // the reset did move the absolute one
}

TEST(LocalPosition, HoldsAtRestAndIsPulledSlowlyInMotion) {
  LocalPosition lp(100.0);
  LocalPosition::Step s;
  s.dt_s = 0.01;
  s.velocity_known = true;
  s.absolute_known = true;
  s.abs_ned_m = Vector3d(5.0, 0.0, 0.0);  // anchored here: the target is 5 m - anchor
  s.vel_var_m2_s2 = Vector3d::Constant(1e-4);
  s.at_rest = true;
  s.v_ned_m_s = Vector3d(0.3, 0.0, 0.0);  // what a GNSS correction left in the velocity
  for (int i = 0; i < 100; ++i) lp.step(s);
  EXPECT_EQ(lp.ned_m(), Vector3d::Zero());
  // Out of the estimator's rest, the IMU no longer quiet (a stop's mean specific force still
  // settling) but the velocity a stop leaves (2 cm/s): still, the rest is held.
  s.at_rest = false;
  s.v_ned_m_s = Vector3d(0.0, 0.02, 0.0);
  lp.step(s);
  EXPECT_EQ(lp.ned_m(), Vector3d::Zero());
  // In motion (east) the absolute position moves 10 m north at once: the local one follows at
  // dt / tau (its variance, however small, is all of it: the absolute's is zero here).
  s.v_ned_m_s = Vector3d(0.0, 0.5, 0.0);
  s.abs_ned_m = Vector3d(15.0, 0.0, 0.0);
  lp.step(s);
  EXPECT_NEAR(lp.ned_m().x(), 10.0 * 0.01 / 100.0, 1e-12);
  // East: 5 mm, and the first 1/25 of the 0.2 mm the slow step moved (taken in over 0.25 s),
  // pulled back towards 0 at dt / tau too.
  EXPECT_NEAR(lp.ned_m().y(), (0.005 + 0.0002 * 0.01 / 0.25) * (1.0 - 0.01 / 100.0), 1e-12);
  // The rest is not held past that motion: slow again, with the IMU loud, it moves.
  const Vector3d moving = lp.ned_m();
  s.v_ned_m_s = Vector3d(0.0, 0.02, 0.0);
  s.abs_ned_m = moving + Vector3d(5.0, 0.0, 0.0);  // anchored at 5 m: the pull's target is here
  lp.step(s);
  EXPECT_NEAR(lp.ned_m().y(), moving.y() + 0.0002 + (0.0002 - 0.0002 * 0.04) * 0.04, 1e-7);
  EXPECT_GT(lp.var_m2().x(), 0.0);
  // Out of the estimator's rest (a noisy GNSS speed) but with a quiet IMU and a velocity of a
  // correction's size: still. A quiet IMU at a steady 0.5 m/s: motion.
  const Vector3d held = lp.ned_m();
  s.abs_ned_m = held + Vector3d(5.0, 0.0, 0.0);  // the pull's target where it is: no pull
  s.imu_quiet = true;
  s.v_ned_m_s = Vector3d(0.0, 0.0, 0.02);
  lp.step(s);
  EXPECT_EQ(lp.ned_m(), held);
  s.v_ned_m_s = Vector3d(0.5, 0.0, 0.0);
  lp.step(s);
  EXPECT_GT(lp.ned_m().x(), held.x() + 0.004);
}

TEST(LocalPosition, ASlowStartFromARestIsTakenInOnceTheMotionShows) {
  LocalPosition lp(1e6);
  LocalPosition::Step s;
  s.dt_s = 0.01;
  s.velocity_known = true;
  s.at_rest = true;
  for (int i = 0; i < 10; ++i) lp.step(s);
  // Off the estimator's rest the velocity ramps up at 0.2 m/s^2: below 5 cm/s (0.25 s) it cannot
  // tell motion from a correction and holds, then it moves, and after the catch-up it has all of
  // it: 0.1 * t^2 over 1 s, then 0.2 m/s.
  s.at_rest = false;
  s.imu_quiet = true;
  double moved_m = 0.0;
  for (int i = 1; i <= 100; ++i) {
    s.v_ned_m_s = Vector3d(0.2 * 0.01 * i, 0.0, 0.0);
    lp.step(s);
    moved_m += s.v_ned_m_s.x() * s.dt_s;
    if (i == 20) {
      EXPECT_EQ(lp.ned_m().x(), 0.0);  // 4 cm/s: not yet
    }
  }
  for (int i = 0; i < 100; ++i) {  // on at 0.2 m/s while the catch-up ends
    lp.step(s);
    moved_m += s.v_ned_m_s.x() * s.dt_s;
  }
  EXPECT_NEAR(lp.ned_m().x(), moved_m, 1e-5);
  // A correction's flicker (slow, off the rest for 0.2 s, then at rest again) moves nothing.
  LocalPosition flicker(1e6);
  s.imu_quiet = false;
  s.v_ned_m_s = Vector3d::Zero();
  s.at_rest = true;
  flicker.step(s);
  s.at_rest = false;
  s.v_ned_m_s = Vector3d(0.03, 0.0, 0.0);
  for (int i = 0; i < 20; ++i) flicker.step(s);
  s.at_rest = true;
  flicker.step(s);
  s.at_rest = false;
  s.v_ned_m_s = Vector3d(0.5, 0.0, 0.0);
  flicker.step(s);
  EXPECT_NEAR(flicker.ned_m().x(), 0.005, 1e-12);
}

TEST(LocalPosition, ThePullLeansOnTheAbsoluteOnlyAsFarAsItsOwnDriftHasGrown) {
  // A drive from a rest: the local position's variance is what 1 s of a 0.02 m/s velocity
  // sigma can have drifted (0.02 m), the absolute position is 5 m off with a 2 m sigma (a
  // receiver's wander): the pull is 1e-4 of the flat dt / tau, a tenth of a millimetre a second.
  LocalPosition lp(100.0);
  LocalPosition::Step s;
  s.dt_s = 0.01;
  s.velocity_known = true;
  s.absolute_known = true;
  s.abs_ned_m = Vector3d::Zero();  // anchored at the start
  s.abs_var_m2 = Vector3d::Constant(4.0);
  s.vel_var_m2_s2 = Vector3d::Constant(0.02 * 0.02);
  lp.step(s);
  s.abs_ned_m = Vector3d(5.0, 0.0, 0.0);
  for (int i = 0; i < 99; ++i) lp.step(s);
  const double flat_m = 5.0 * 1.0 / 100.0;  // what a flat pull moves it in 1 s: 5 cm
  EXPECT_GT(lp.ned_m().x(), 0.0);
  EXPECT_LT(lp.ned_m().x(), 1e-3 * flat_m);
  EXPECT_NEAR(lp.var_m2().x(), 0.02 * 0.02, 1e-6);
  // Hours later its drift can be far larger than the absolute error: it follows at dt / tau.
  LocalPosition far(100.0);
  s.abs_ned_m = Vector3d::Zero();
  s.vel_var_m2_s2 = Vector3d::Constant(1e4);  // 100 m/s sigma: one step leaves 1 m^2
  far.step(s);
  s.vel_var_m2_s2 = Vector3d::Zero();
  s.abs_var_m2 = Vector3d::Constant(1e-6);
  s.abs_ned_m = Vector3d(10.0, 0.0, 0.0);
  const Vector3d before = far.ned_m();
  far.step(s);
  EXPECT_NEAR(far.ned_m().x() - before.x(), (10.0 - before.x()) * 0.01 / 100.0, 1e-8);
}

}  // namespace
}  // namespace insd::ins
