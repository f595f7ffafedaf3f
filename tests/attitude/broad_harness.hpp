// Runs an attitude filter over one BROAD trial and scores it with BROAD's metric (libs/eval).
//
// The IMU and magnetometer rows are fed in timestamp order (IMU first on equal stamps); after the
// samples of a truth timestamp the estimate q_nb (body -> NED) is converted to ENU and compared
// with the truth (sensor -> ENU). RMSE over rows with moving = 1 and a finite truth.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <Eigen/Geometry>

#include "insd/asl/asl_streams.hpp"
#include "insd/eval/attitude_error.hpp"
#include "insd/navmath/rotation.hpp"
#include "stamped_core.hpp"

namespace insd::attitude::testing {

struct BroadScore {
  double total_deg = 0.0;
  double heading_deg = 0.0;
  double inclination_deg = 0.0;
  std::size_t scored = 0;
};

inline std::filesystem::path broad_folder(const std::string& trial) {
  const char* data = std::getenv("INSD_DATA_DIR");
  const std::filesystem::path root = data != nullptr ? data : "/work/shared/data";
  return root / "broad" / trial;
}

inline constexpr const char* kBroadTrials[] = {
    "02_undisturbed_slow_rotation_B",   "06_undisturbed_fast_rotation_A",
    "11_undisturbed_slow_translation_B", "16_undisturbed_fast_translation_B",
    "25_disturbed_tapping_B",           "27_disturbed_phone_vibration_B",
    "30_disturbed_stationary_magnet_C", "33_disturbed_attached_magnet_2cm"};

// Filter: on_imu(const ImuSample&), on_mag(const MagSample&), Eigen::Quaterniond q_nb().
template <class Filter>
BroadScore score_broad_trial(const std::filesystem::path& folder, Filter& filter) {
  const auto imu = asl::read_imu(folder);
  const auto mag = asl::read_mag(folder);
  const auto truth = asl::read_truth(folder);
  std::size_t i = 0, j = 0;
  double se_total = 0.0, se_heading = 0.0, se_incl = 0.0;
  std::size_t n = 0;
  for (const auto& row : truth.rows) {
    while (i < imu.size() || j < mag.size()) {
      const bool imu_next = j >= mag.size() || (i < imu.size() && imu[i].t_ns <= mag[j].t_ns);
      const std::int64_t t = imu_next ? imu[i].t_ns : mag[j].t_ns;
      if (t > row.t_ns) break;
      if (imu_next) {
        filter.on_imu(imu[i++]);
      } else {
        filter.on_mag(mag[j++]);
      }
    }
    const Eigen::Quaterniond q_truth(row.q[0], row.q[1], row.q[2], row.q[3]);
    if (!row.moving || !q_truth.coeffs().allFinite()) continue;
    const auto err = eval::broad_attitude_error(navmath::enu_attitude_from_ned(filter.q_nb()),
                                                q_truth.normalized());
    se_total += err.total_rad * err.total_rad;
    se_heading += err.heading_rad * err.heading_rad;
    se_incl += err.inclination_rad * err.inclination_rad;
    ++n;
  }
  BroadScore s;
  s.scored = n;
  if (n == 0) return s;
  const double k = 180.0 / 3.14159265358979323846;
  s.total_deg = k * std::sqrt(se_total / static_cast<double>(n));
  s.heading_deg = k * std::sqrt(se_heading / static_cast<double>(n));
  s.inclination_deg = k * std::sqrt(se_incl / static_cast<double>(n));
  return s;
}

inline constexpr double kBroadRate_hz = 285.714286;  // the IMU rate of the BROAD trials

// One trial through Core (its defaults) fed at BROAD's rate as the plugins feed it, scored, and
// its line printed (the README's table).
template <class Core>
BroadScore run_broad_trial(const char* label, const char* trial) {
  StampedCore<Core> f(kBroadRate_hz);
  const BroadScore s = score_broad_trial(broad_folder(trial), f);
  std::printf("%-10s %-36s total %6.2f heading %6.2f inclination %6.2f deg (%zu)\n", label, trial, s.total_deg,
              s.heading_deg, s.inclination_deg, s.scored);
  return s;
}

// All eight trials, each line printed, then their means.
template <class Core>
void run_all_broad_trials(const char* label) {
  double t = 0.0, h = 0.0, i = 0.0;
  for (const char* trial : kBroadTrials) {
    const BroadScore s = run_broad_trial<Core>(label, trial);
    t += s.total_deg;
    h += s.heading_deg;
    i += s.inclination_deg;
  }
  std::printf("%s mean total %.2f heading %.2f inclination %.2f deg\n", label, t / 8, h / 8, i / 8);
}

}  // namespace insd::attitude::testing
