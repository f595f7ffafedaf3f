// uav_outage_budget: the error budget of a multirotor's 20 s GNSS outage, in process (not a test:
// prints figures). Flies development flights of varied physics (drag coefficient, wind, gusts and
// their time constant, headings), each also with one error source switched off in the simulator
// (no gusts, no accelerometer bias, no GNSS wander, no gyro bias, no vibration; the
// accelerometer's vibration alone, its rotor-frequency sine alone, its broadband part alone, the
// gyro's alone; or "ideal": no gusts, gyro bias or vibration), runs the INS with the service's
// multirotor defaults plus the [estimator.ekf.ins] TOML lines given as arguments, and prints per
// run: the error at the outage's end (and without drag), the position and velocity error at its
// start, the velocity error through it and at its end, the wind learnt by its start against the
// simulated mean wind (the gust of that moment is in it), the drag coefficient learnt against the
// simulated one, the accelerometer bias learnt (body x, y), the heading error, and the drag gate
// (the largest test ratio in the outage, > 1 rejected; the share of the outage's samples after
// an unfused window).
//
//   build/release/bin/uav_outage_budget ['wind_walk_m_s2_sqrt_hz = 0.1'] [--no-ablation]
//       [--no-baseline] [--draws N] [--file plugins/sim/flights/uav_survey.toml]...
// --draws N flies each physics with N seeds; --file adds whole flight definitions (their own
// outage); BUDGET_VARIANTS="no-gust,no-vib" flies only those ablations beside the full physics.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "uav_flight_runner.hpp"

namespace {

using insd::ins::testing::UavRun;
using insd::ins::testing::UavSample;

struct Physics {
  const char* name;
  int seed;
  double k_1_s, wind_n_m_s, wind_e_m_s, gust_m_s, gust_time_s, yaw_deg;
};

// Take-off, a spin, training legs in three body directions with GNSS, then a 20 s outage over a
// forward leg that turns (yaw rate) half-way: the bias rotates against the wind there.
std::string flight_text(const Physics& p, const std::string& extra) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"(
duration_s = 150.0
random_seed = %d
drag_coefficient_1_s = %.3f
wind_ned_m_s = [%.2f, %.2f, 0.0]
gust_sigma_m_s = [%.2f, %.2f, 0.3]
gust_time_s = %.1f
initial_heading_deg = %.1f
flight = [
  { kind = "hover", duration_s = 6.0 },
  { kind = "takeoff", duration_s = 12.0, height_m = 25.0 },
  { kind = "yaw", duration_s = 6.0, yaw_deg = 60.0 },
  { kind = "leg", duration_s = 24.0, forward_m_s = 7.0 },
  { kind = "leg", duration_s = 10.0, right_m_s = -4.0 },
  { kind = "leg", duration_s = 22.0, forward_m_s = -5.0, right_m_s = 2.0 },
  { kind = "leg", duration_s = 20.0, forward_m_s = 6.0, climb_m = 5.0 },
  { kind = "leg", duration_s = 15.0, forward_m_s = 5.0, yaw_rate_deg_s = 6.0 },
  { kind = "hover", duration_s = 5.0 },
  { kind = "land", duration_s = 10.0 },
  { kind = "hover", duration_s = 12.0 },
]
gps_outages = [[96.0, 116.0]]
)",
                p.seed, p.k_1_s, p.wind_n_m_s, p.wind_e_m_s, p.gust_m_s, p.gust_m_s, p.gust_time_s, p.yaw_deg);
  return std::string(buf) + extra;
}

double heading_error_deg(const UavSample& s) {
  const double yaw_est = insd::navmath::euler_from_quat(s.q_nb_est).z();
  const double yaw_true = insd::navmath::euler_from_quat(s.q_nb_true).z();
  return insd::navmath::rad_to_deg(insd::navmath::wrap_pi(yaw_est - yaw_true));
}

void report(const char* name, const char* variant, const Physics& p, const UavRun& run, double end_no_drag_m) {
  const UavSample* start = nullptr;
  const UavSample* end = nullptr;
  double dv_sq_sum = 0.0, ratio_max = 0.0;
  int n = 0, n_rejected = 0;
  for (const UavSample& s : run.samples) {
    if (s.t_ns <= run.outage_start_ns) start = &s;
    if (s.t_ns < run.outage_end_ns) end = &s;
    if (s.t_ns >= run.outage_start_ns && s.t_ns < run.outage_end_ns) {
      dv_sq_sum += (s.v_est_ned_m_s - s.v_true_ned_m_s).head<2>().squaredNorm();
      ++n;
      // Truth samples outnumber drag updates: a rejection is counted once per truth sample it holds.
      if (std::isfinite(s.drag_ratio)) ratio_max = std::max(ratio_max, static_cast<double>(s.drag_ratio));
      if (!s.drag_fused) ++n_rejected;
    }
  }
  if (start == nullptr || end == nullptr) return;
  const double dv0 = (start->v_est_ned_m_s - start->v_true_ned_m_s).head<2>().norm();
  const double dv1 = (end->v_est_ned_m_s - end->v_true_ned_m_s).head<2>().norm();
  const double dp0 = (start->p_est_ned_m - start->p_true_ned_m).head<2>().norm();
  const double dp1 = (end->p_est_ned_m - end->p_true_ned_m).head<2>().norm();
  const Eigen::Vector2d dw = start->wind_est_ned_m_s.head<2>() - Eigen::Vector2d(p.wind_n_m_s, p.wind_e_m_s);
  std::printf("%-8s %-9s end %6.2f m (no drag %6.2f) | start dp %4.2f dv %4.2f | outage dv rms %4.2f end %4.2f | "
              "wind err %5.2f %5.2f | k %.3f/%.2f | ba %6.3f %6.3f | yaw err %5.2f deg | "
              "drag gate max %.3f, unfused %.0f %%\n",
              name, variant, dp1, end_no_drag_m, dp0, dv0, std::sqrt(dv_sq_sum / std::max(n, 1)), dv1, dw.x(),
              dw.y(), start->drag_coeff_est_1_s, p.k_1_s, start->accel_bias_est_m_s2.x(),
              start->accel_bias_est_m_s2.y(), heading_error_deg(*start), ratio_max,
              100.0 * n_rejected / std::max(n, 1));
}

}  // namespace

int main(int argc, char** argv) {
  std::string options;
  bool ablation = true, no_drag = true;
  int draws = 1;
  std::vector<std::string> files;  // --file: flight definitions (plugins/sim/flights/*.toml form) flown as they are
  const char* only = std::getenv("BUDGET_VARIANTS");  // e.g. "no-gbias,no-vib": the ablations to fly
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-ablation") == 0) {
      ablation = false;
    } else if (std::strcmp(argv[i], "--file") == 0 && i + 1 < argc) {
      files.emplace_back(argv[++i]);
    } else if (std::strcmp(argv[i], "--draws") == 0 && i + 1 < argc) {
      draws = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--no-baseline") == 0) {
      no_drag = false;
    } else {
      options += std::string(argv[i]) + "\n";
    }
  }
  std::vector<Physics> flights = {
      {"cfg", 21, 0.30, 2.1, 2.1, 1.0, 3.0, 0.0},   {"cfg31", 31, 0.30, 2.1, 2.1, 1.0, 3.0, 0.0},
      {"cfg41", 41, 0.30, 2.1, 2.1, 1.0, 3.0, 0.0}, {"gusty", 57, 0.20, -4.0, -3.0, 1.5, 5.0, 140.0},
      {"stiff", 63, 0.45, 0.0, 5.0, 0.8, 4.0, -60.0}, {"calm", 71, 0.15, 1.0, -0.5, 0.3, 3.0, 200.0},
  };
  // --draws N: each physics flown with N random seeds (other noise, biases, gusts, GNSS wander).
  const std::size_t n_physics = flights.size();
  for (int d = 1; d < draws; ++d) {
    for (std::size_t i = 0; i < n_physics; ++i) {
      Physics p = flights[i];
      p.seed += 1000 * d;
      flights.push_back(p);
    }
  }
  struct Variant {
    const char* name;
    const char* extra;
  };
  const std::vector<Variant> variants = {
      {"full", ""},
      {"no-gust", "gust_sigma_m_s = [0.0, 0.0, 0.0]\n"},
      {"no-abias", "accel_bias_sigma_mg = 0.0\naccel_bias_rw_ug_rts = 0.0\n"},
      {"no-wander", "gps_pos_noise_m = 0.0\ngps_alt_noise_m = 0.0\n"},
      {"no-gbias", "gyro_bias_sigma_deg_s = 0.0\ngyro_bias_rw_deg_s_rts = 0.0\n"},
      {"no-vib", "vibration_accel_rms_m_s2 = [0.0, 0.0, 0.0]\nvibration_accel_noise_m_s2 = 0.0\n"
                 "vibration_gyro_rms_deg_s = [0.0, 0.0, 0.0]\nvibration_gyro_noise_deg_s = 0.0\n"},
      {"no-avib", "vibration_accel_rms_m_s2 = [0.0, 0.0, 0.0]\nvibration_accel_noise_m_s2 = 0.0\n"},
      {"no-asine", "vibration_accel_rms_m_s2 = [0.0, 0.0, 0.0]\n"},
      {"no-awhite", "vibration_accel_noise_m_s2 = 0.0\n"},
      {"no-gvib", "vibration_gyro_rms_deg_s = [0.0, 0.0, 0.0]\nvibration_gyro_noise_deg_s = 0.0\n"},
      {"ideal", "gust_sigma_m_s = [0.0, 0.0, 0.0]\ngyro_bias_sigma_deg_s = 0.0\ngyro_bias_rw_deg_s_rts = 0.0\n"
                "vibration_accel_rms_m_s2 = [0.0, 0.0, 0.0]\nvibration_accel_noise_m_s2 = 0.0\n"
                "vibration_gyro_rms_deg_s = [0.0, 0.0, 0.0]\nvibration_gyro_noise_deg_s = 0.0\n"},
  };
  double sum = 0.0, sum_no_drag = 0.0;
  int n_full = 0;
  for (const Physics& p : flights) {
    for (const Variant& v : variants) {
      if (!ablation && std::strcmp(v.name, "full") != 0) continue;
      if (only != nullptr && std::strcmp(v.name, "full") != 0 && std::strstr(only, v.name) == nullptr) continue;
      const insd::ins::testing::UavFlight f = insd::ins::testing::fly_uav(flight_text(p, v.extra));
      const UavRun run = insd::ins::testing::run_ins(f, insd::VehicleKind::kMultirotor, options);
      const double base = no_drag ? insd::ins::testing::outage_end_error_m(insd::ins::testing::run_ins(
                                        f, insd::VehicleKind::kMultirotor, options + "drag = \"off\"\n"))
                                  : std::nan("");
      report(p.name, v.name, p, run, base);
      if (std::strcmp(v.name, "full") == 0) {
        sum += insd::ins::testing::outage_end_error_m(run);
        sum_no_drag += base;
        ++n_full;
      }
      std::fflush(stdout);
    }
  }
  for (const std::string& path : files) {
    const insd::ins::testing::UavFlight f = insd::ins::testing::fly_uav_file(path);
    const UavRun run = insd::ins::testing::run_ins(f, insd::VehicleKind::kMultirotor, options);
    const Physics unknown{path.c_str(), 0, std::nan(""), std::nan(""), std::nan(""), 0.0, 0.0, 0.0};
    report(path.substr(path.find_last_of('/') + 1).c_str(), "file", unknown, run, std::nan(""));
    sum += insd::ins::testing::outage_end_error_m(run);
    ++n_full;
    std::fflush(stdout);
  }
  std::printf("mean outage end error over %d flights: drag %.2f m, no drag %.2f m\n", n_full, sum / n_full,
              sum_no_drag / n_full);
  return 0;
}
