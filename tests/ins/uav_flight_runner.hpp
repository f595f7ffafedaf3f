// Flies the simulated multirotor (plugins/sim, from config/sim-uav.toml's source with overrides)
// through the INS/GNSS filter in process and scores it against the simulator's truth: the
// drag-fusion tests' harness.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/ins/ins_params.hpp"
#include "insd/plugin.hpp"
#include "insd/records.hpp"

namespace insd::ins::testing {

// One flight's records (IMU, magnetometer, GNSS, truth) and the site the simulator declares.
struct UavFlight {
  std::vector<SensorRecord> records;
  SiteInfo site{};
};

// `overrides`: TOML lines replacing keys of config/sim-uav.toml's [[source]] table.
UavFlight fly_uav(const std::string& overrides);
// A whole flight file's sim source (plugins/sim/flights/uav_*.toml: its [[source]] table replaces
// config/sim-uav.toml's keys), flown in process.
UavFlight fly_uav_file(const std::string& path);

// The INS's output beside the truth at every truth sample once the position is valid.
struct UavSample {
  std::int64_t t_ns = 0;
  Eigen::Vector3d p_est_ned_m, p_true_ned_m;
  Eigen::Vector3d v_est_ned_m_s, v_true_ned_m_s;
  Eigen::Matrix3d r_nb_true;
  Eigen::Quaterniond q_nb_est, q_nb_true;
  Eigen::Vector3d wind_est_ned_m_s;
  Eigen::Vector3d accel_bias_est_m_s2;  // the filter's (body FRD), for the outage's error budget
  double drag_coeff_est_1_s = 0.0;
  float drag_ratio = 0.0F;  // the last drag update's test ratio (> 1: rejected; NaN: none yet)
  bool drag_fused = false;  // the last drag window was fused
  bool dead_reckoning = false;
  bool at_rest = false;  // the filter's rest (zero-velocity updates on)
};

struct UavRun {
  std::vector<UavSample> samples;
  std::int64_t outage_start_ns = 0, outage_end_ns = 0;  // the longest gap between fixes
  double drag_coeff_1_s = 0.0;  // learnt at the end
  double gyro_scale_z = 0.0, gyro_scale_z_sd = 0.0;  // learnt at the end, and its 1-sigma
};

// Runs the flight through InsEstimator with the service's defaults for `vehicle` plus the TOML
// `ins_options` ([estimator.ekf.ins] keys), fed every record the service's estimator takes: IMU,
// magnetometer, GNSS and barometer (the barometer's were dropped once, which made every in-process
// flight a flight without one: the survey's velocity 0.263 m/s against the service's 0.158).
UavRun run_ins(const UavFlight& flight, VehicleKind vehicle, const std::string& ins_options);

// The simulator's gyro z scale-factor error, measured from a flight's records: the z gyro's
// reading less the truth's rotation (both over each IMU step), regressed on that rotation (the
// intercept takes the bias and the Earth's rate; vibration and noise average out over a flight).
double simulated_gyro_z_scale(const UavFlight& flight);

// Horizontal error at the last sample before the outage's end (the first fix after it).
double outage_end_error_m(const UavRun& run);
// Horizontal RMSE over [from_ns, to_ns).
double horizontal_rmse_m(const UavRun& run, std::int64_t from_ns, std::int64_t to_ns);

// Over the whole run, as insd-eval scores a flight: horizontal, 3-D velocity and total attitude
// (the rotation angle between estimate and truth) RMSE.
struct UavScores {
  double horizontal_m = 0.0, velocity_m_s = 0.0, attitude_deg = 0.0;
};
UavScores score_run(const UavRun& run);

}  // namespace insd::ins::testing
