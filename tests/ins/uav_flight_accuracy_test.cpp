// The simulated UAV flights insd-accuracy scores (plugins/sim/flights/uav_*.toml, tuned on), flown
// through the INS in process with the service's multirotor defaults and held to what this build
// achieves: horizontal, velocity and attitude RMSE over the flight and the survey's 20 s outage
// end, each bound about 15 % above the figure measured when it was set (so a regression of that
// size fails). In process, not through the NMEA parser and the recorder: the figures are close to
// but not the same as `insd-accuracy --data build/release/uav-data`'s.
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "uav_flight_runner.hpp"

namespace insd::ins {
namespace {

using testing::UavRun;
using testing::UavScores;

struct Bounds {
  double horizontal_m, velocity_m_s, attitude_deg, outage_end_m;  // outage_end_m < 0: no outage
};

void fly_and_check(const char* file, const Bounds& b) {
  const std::string path = std::string(INSD_SIM_FLIGHTS_DIR) + "/" + file;
  const testing::UavFlight flight = testing::fly_uav_file(path);
  ASSERT_FALSE(flight.records.empty()) << path;
  const UavRun run = testing::run_ins(flight, VehicleKind::kMultirotor, "");
  ASSERT_GT(run.samples.size(), 10'000u);  // the truth at 100 Hz over minutes of flight
  const UavScores s = testing::score_run(run);
  const double end_m = testing::outage_end_error_m(run);
  std::printf("%s: horizontal %.2f m, velocity %.3f m/s, attitude %.2f deg, outage end %.2f m "
              "(outage %.1f s)\n",
              file, s.horizontal_m, s.velocity_m_s, s.attitude_deg, end_m,
              static_cast<double>(run.outage_end_ns - run.outage_start_ns) * 1e-9);
  EXPECT_LT(s.horizontal_m, b.horizontal_m);
  EXPECT_LT(s.velocity_m_s, b.velocity_m_s);
  EXPECT_LT(s.attitude_deg, b.attitude_deg);
  if (b.outage_end_m >= 0.0) {
    EXPECT_GT(run.outage_end_ns - run.outage_start_ns, 19'000'000'000);  // the flight's 20 s gap
    EXPECT_LT(end_m, b.outage_end_m);
  }
}

// Measured: 1.63 m, 0.155 m/s, 0.96 deg, outage end 3.32 m, as the service's replay of the same
// flight (1.62 m, 0.158 m/s, 0.88 deg, 3.30 m). Until the harness fed the barometer (run_ins
// dropped its records, which the service fuses) 1.65 m, 0.263 m/s, 0.95 deg, 3.71 m, under
// bounds of 1.85 m, 0.30 m/s, 1.12 deg and 4.2 m. The issue
// asks for the raw GPS's 1.85 m, 0.15 m/s, 1 deg and 3 m: the bounds hold what is achieved, not the
// goal. Before the motor field became three INS states, the GNSS wander a receiver-class state and
// the drag left v_down out: 1.66 m, 0.215 m/s, 1.83 deg, 2.47 m; before the motor field was on by
// default and the wind walked at gust rate: 5.05 m, 0.560 m/s, 3.33 deg, 27.9 m.
TEST(UavFlightAccuracy, SurveyWithItsOutage) { fly_and_check("uav_survey.toml", {1.85, 0.18, 1.10, 3.8}); }

// Measured: 0.90 m, 0.129 m/s, 0.70 deg with the barometer fed (no outage; 0.222 m/s and 0.73 deg
// without it, under bounds of 1.0 m, 0.25 m/s, 0.85 deg; with the gyro's z scale a state: it was
// 0.236 m/s and 0.86 deg); before the changes above 0.87 m, 0.325 m/s, 1.00 deg; before the
// motor field: 0.80 m, 0.507 m/s, 2.77 deg.
TEST(UavFlightAccuracy, FigureEights) { fly_and_check("uav_figure8.toml", {1.0, 0.15, 0.82, -1.0}); }

// A multirotor whose hover shakes nothing (a stiff mount; the held-out simulator varies
// vibration, down to none): 30 s of hover at 10 m in light air is as quiet as the pad, yet no rest
// may be declared up there (a zero-velocity update in the air holds the vehicle against the wind
// and moves the take-off height). On the ground, before and after, the rests still come.
TEST(UavFlightAccuracy, AQuietHoverIsNotARest) {
  const testing::UavFlight flight = testing::fly_uav(
      "vibration_accel_rms_m_s2 = [0.0, 0.0, 0.0]\nvibration_accel_noise_m_s2 = 0.0\n"
      "vibration_gyro_rms_deg_s = [0.0, 0.0, 0.0]\nvibration_gyro_noise_deg_s = 0.0\n"
      "wind_ned_m_s = [0.5, 0.3, 0.0]\ngust_sigma_m_s = [0.1, 0.1, 0.05]\nduration_s = 75.0\n"
      "flight = [{ kind = \"hover\", duration_s = 8.0 }, { kind = \"takeoff\", duration_s = 8.0, height_m = 10.0 },"
      " { kind = \"hover\", duration_s = 30.0 }, { kind = \"land\", duration_s = 10.0 },"
      " { kind = \"hover\", duration_s = 15.0 }]\n");
  ASSERT_FALSE(flight.records.empty());
  const UavRun run = testing::run_ins(flight, VehicleKind::kMultirotor, "");
  ASSERT_GT(run.samples.size(), 3'000u);
  const double ground_down_m = run.samples.front().p_true_ned_m.z();
  int rests_aloft = 0, rests_after_landing = 0;
  for (const testing::UavSample& s : run.samples) {
    const double height_m = ground_down_m - s.p_true_ned_m.z();
    if (s.at_rest && height_m > 3.0) ++rests_aloft;
    if (s.at_rest && s.t_ns > run.samples.back().t_ns - 8'000'000'000) ++rests_after_landing;
  }
  const UavScores sc = testing::score_run(run);
  std::printf("quiet hover: %d rest samples above 3 m, %d in the last 8 s on the ground; velocity %.3f m/s\n",
              rests_aloft, rests_after_landing, sc.velocity_m_s);
  EXPECT_EQ(rests_aloft, 0);
  EXPECT_GT(rests_after_landing, 300);  // most of the last 8 s at 100 Hz
}

// A landing on a roof 8 m above the pad, then 40 s on it with the motors off and GNSS lost for
// the last 38 (a building's shadow). The height rule above kept any rest off it: the drag model
// stayed on, reading the roof's still accelerometer as an airspeed of zero, and the INS
// dead-reckoned on it. This airframe's motors were heard in the air (its vibration is beyond any
// rest), so its quiet IMU on the roof is a rest.
TEST(UavFlightAccuracy, ALandingAboveThePadIsARest) {
  testing::UavFlight flight = testing::fly_uav(
      "duration_s = 86.0\ngps_outages = [[48.0, 86.0]]\n"
      "flight = [{ kind = \"hover\", duration_s = 6.0 }, { kind = \"takeoff\", duration_s = 8.0, height_m = 20.0 },"
      " { kind = \"leg\", duration_s = 20.0, forward_m_s = 5.0 }, { kind = \"land\", duration_s = 12.0, height_m = 8.0 },"
      " { kind = \"hover\", duration_s = 40.0 }]\n");
  ASSERT_FALSE(flight.records.empty());
  const UavRun run = testing::run_ins(flight, VehicleKind::kMultirotor, "");
  ASSERT_GT(run.samples.size(), 3'000u);
  const std::int64_t t0 = run.samples.front().t_ns;
  const auto s_at = [&](double t_s) {
    const auto it = std::lower_bound(run.samples.begin(), run.samples.end(), t0 + static_cast<std::int64_t>(t_s * 1e9),
                                     [](const testing::UavSample& s, std::int64_t t) { return s.t_ns < t; });
    return it == run.samples.end() ? run.samples.back() : *it;
  };
  int rests_on_roof = 0;
  double touchdown_s = -1.0, first_rest_s = -1.0;
  for (const testing::UavSample& s : run.samples) {
    const double t_s = static_cast<double>(s.t_ns - t0) * 1e-9;
    if (t_s > 30.0 && touchdown_s < 0.0 && s.v_true_ned_m_s.norm() < 1e-6) touchdown_s = t_s;
    if (s.at_rest && touchdown_s >= 0.0 && first_rest_s < 0.0) first_rest_s = t_s;
    if (s.at_rest && s.t_ns > run.samples.back().t_ns - 8'000'000'000) ++rests_on_roof;
  }
  // The outage began about 2 s after the touchdown; the estimate's walk from then to the end.
  const testing::UavSample a = s_at(touchdown_s + 3.0), b = run.samples.back();
  const double walk_m = ((b.p_est_ned_m - a.p_est_ned_m) - (b.p_true_ned_m - a.p_true_ned_m)).head<2>().norm();
  std::printf("landed 8 m above the pad: at rest %.1f s after the touchdown, %d rest samples in the last 8 s; the "
              "position walked %.2f m in 37 s without GNSS\n", first_rest_s - touchdown_s, rests_on_roof, walk_m);
  // Measured: at rest 2.4 s after the touchdown, 0.00 m; before, 22 s and 0.58 m.
  ASSERT_GE(touchdown_s, 0.0);
  EXPECT_GE(first_rest_s, touchdown_s);
  EXPECT_LT(first_rest_s - touchdown_s, 3.4);
  EXPECT_GT(rests_on_roof, 300);  // most of the last 8 s at 100 Hz
  EXPECT_LT(walk_m, 0.02);
}

// Taken off a second after power-up (or half of one): no rest to align on, so the INS levels in
// the climb and takes its first heading from a field its motors already add to (the first
// heading's sigma carries that field, 25 deg and more). Two things had made that flight's
// attitude 10 to 42 deg wrong for all of it: the climb's pitching into the wind learnt as gyro
// bias (GNSS's horizontal speed said "standing"), and GNSS velocity updates in the hover turning
// that uncertain heading by tens of degrees (the covariance correlates them through the rotors'
// vibration and the tilt's error, not through anything GNSS can see). Now a multirotor's mean
// rate is no bias, and an uncertain heading is held out of GNSS updates in a hover.
TEST(UavFlightAccuracy, ATakeOffASecondAfterPowerUpFliesOnTheRightAttitude) {
  // Bounds about 15 % above what each measures (below).
  struct Case {
    const char* pad_s;
    double attitude_bound_deg, velocity_bound_m_s;
  };
  for (const Case& c : {Case{"1.0", 1.10, 0.185}, Case{"0.5", 1.07, 0.182}}) {
    const char* pad_s = c.pad_s;
    const std::string flight_toml =
        std::string("duration_s = 120.0\nflight = [{ kind = \"hover\", duration_s = ") + pad_s +
        " }, { kind = \"takeoff\", duration_s = 8.0, height_m = 10.0 }, { kind = \"hover\", duration_s = 5.0 },"
        " { kind = \"yaw\", duration_s = 8.0, yaw_deg = 90.0 }, { kind = \"leg\", duration_s = 15.0, forward_m_s = 4.0 },"
        " { kind = \"leg\", duration_s = 15.0, right_m_s = 4.0 }, { kind = \"leg\", duration_s = 15.0, forward_m_s = -4.0, climb_m = 10.0 },"
        " { kind = \"leg\", duration_s = 15.0, right_m_s = -4.0, climb_m = -10.0 }, { kind = \"hover\", duration_s = 5.0 },"
        " { kind = \"land\", duration_s = 10.0 }, { kind = \"hover\", duration_s = 5.0 }]\n";
    const testing::UavFlight flight = testing::fly_uav(flight_toml);
    ASSERT_FALSE(flight.records.empty());
    const UavRun run = testing::run_ins(flight, VehicleKind::kMultirotor, "");
    ASSERT_GT(run.samples.size(), 5'000u);
    const UavScores sc = testing::score_run(run);
    const double first_s = static_cast<double>(run.samples.front().t_ns - flight.records.front().t_ns()) * 1e-9;
    std::printf("take-off %s s after power-up: a position after %.1f s; attitude RMSE %.2f deg, velocity %.3f m/s, "
                "horizontal %.2f m\n", pad_s, first_s, sc.attitude_deg, sc.velocity_m_s, sc.horizontal_m);
    // Measured: 0.95 / 0.93 deg, 0.161 / 0.159 m/s; 1.44 / 1.36 deg and 0.160 / 0.158 m/s before
    // the velocity carried a heading error times a tilt error (add_heading_tilt_noise: in the
    // climb the first heading is tens of degrees uncertain), with the barometer fed (2.19 / 2.91 deg,
    // 0.280 / 0.322 m/s before the harness fed it, under bounds of 2.5 / 3.35 deg, 0.33 / 0.37
    // m/s), most of it the heading before the first leg (the unknown motor field's sigma). With the gravity blocks' norm test at a fixed 0.3 m/s^2
    // (before it allowed the accelerometer's offset, AnAccelerometerOffsetAlongGravity...) the
    // 1.0 s take-off aligned a second later, 5.0 s, and scored 1.60 / 2.88 deg: where in the climb
    // a 30 deg-sigma heading starts decides its first minute (over ten draws' physics the mean went
    // 2.59 -> 2.41 deg with the change, and one that never aligned before landing aligns). 2.62 /
    // 3.36 deg before the covariance was linearised about the low-passed specific force; before the
    // mean rate and the heading's hold, 37.6 / 42.2 deg, and 15.7 / 9.8 deg before the first
    // heading carried the unknown field.
    EXPECT_LT(first_s, 4.6) << pad_s;  // 3.0 / 4.0 s
    EXPECT_LT(sc.attitude_deg, c.attitude_bound_deg) << pad_s;
    EXPECT_LT(sc.velocity_m_s, c.velocity_bound_m_s) << pad_s;
  }
}


// A receiver sends each fix some time after its epoch (gps_nmea measures it from the first byte,
// GnssFix::latency_ns: a GGA + RMC burst at 9600 baud takes 150 ms), and the INS compares the fix
// with its own velocity that long ago: its velocity now less its acceleration times the latency.
// On a multirotor that acceleration must not be the last IMU step's, which carries the rotors'
// vibration (1-2 m/s^2 a sample: 0.15-0.3 m/s of noise on every velocity innovation at 150 ms).
UavScores fly_with_latency(const char* file, std::int64_t latency_ns) {
  testing::UavFlight flight = testing::fly_uav_file(std::string(INSD_SIM_FLIGHTS_DIR) + "/" + file);
  for (SensorRecord& r : flight.records) {
    if (r.kind != RecordKind::kGnss) continue;
    r.gnss.t_ns += latency_ns;
    r.gnss.latency_ns = latency_ns;
  }
  std::stable_sort(flight.records.begin(), flight.records.end(),
                   [](const SensorRecord& a, const SensorRecord& b) { return a.t_ns() < b.t_ns(); });
  return testing::score_run(testing::run_ins(flight, VehicleKind::kMultirotor, ""));
}

TEST(UavFlightAccuracy, AReceiversLatencyIsBridgedWithoutTheVibration) {
  const UavScores on_time = fly_with_latency("uav_survey.toml", 0);
  const UavScores late = fly_with_latency("uav_survey.toml", 150'000'000);
  std::printf("survey, fixes on time / 150 ms late: horizontal %.2f / %.2f m, velocity %.3f / %.3f m/s, "
              "attitude %.2f / %.2f deg\n", on_time.horizontal_m, late.horizontal_m, on_time.velocity_m_s,
              late.velocity_m_s, on_time.attitude_deg, late.attitude_deg);
  // Measured: 1.63 / 1.57 m, 0.155 / 0.156 m/s, 0.96 / 0.96 deg (1.65 / 1.59 m, 0.263 / 0.266
  // m/s, 0.95 / 0.94 deg before the harness fed the barometer). Bridged with the last IMU step's acceleration: 1.71 m, 0.326 m/s, 1.44 deg.
  EXPECT_LT(late.horizontal_m, 1.05 * on_time.horizontal_m);
  EXPECT_LT(late.velocity_m_s, 1.05 * on_time.velocity_m_s);
  EXPECT_LT(late.attitude_deg, 1.05 * on_time.attitude_deg);
}

}  // namespace
}  // namespace insd::ins
