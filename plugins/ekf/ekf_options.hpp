// The ekf plugin's declared options, and their translation into the cores' parameter structs.
#pragma once

#include <cstddef>

#include <toml++/toml.h>

#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/ins/seed_position.hpp"
#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::ekf_plugin {

using OT = OptionType;

// Not constexpr: the nested [estimator.ekf.ins] / [estimator.ekf.seed] tables take their option
// lists from libs/ins, which owns them (initialised when the plugin is loaded).
inline const OptionSpec kOptions[] = {
    {.key = "attitude_model", .type = OT::kEnum, .default_toml = "\"quaternion\"",
     .meaning = "quaternion: error-state EKF, no singularity; euler: the seed paper's Euler EKF (singular at +-90 deg pitch)",
     .choices = "quaternion|euler"},
    {.key = "position_model", .type = OT::kEnum, .default_toml = "\"ins\"",
     .meaning = "ins: 15-state INS/GNSS error-state EKF (attitude, velocity, position, biases); "
                "seed: the paper's high-pass double integration from the first fix; none: attitude only",
     .choices = "ins|seed|none"},
    {.key = "ins", .type = OT::kTable, .default_toml = "{}",
     .meaning = "options of position_model = \"ins\" ([estimator.ekf.ins])",
     .children = ins::ins_options().specs, .n_children = ins::ins_options().size},
    {.key = "seed", .type = OT::kTable, .default_toml = "{}",
     .meaning = "options of position_model = \"seed\" ([estimator.ekf.seed])",
     .children = ins::seed_options().specs, .n_children = ins::seed_options().size},
    {.key = "imu_rate_hz", .type = OT::kFloat, .default_toml = "100.0",
     .meaning = "nominal IMU rate (sample time when timestamps are unusable)", .min = 1.0, .max = 10000.0},
    {.key = "gravity_m_s2", .type = OT::kFloat, .default_toml = "9.81",
     .meaning = "local gravity magnitude", .min = 9.7, .max = 9.9},
    {.key = "gyro_noise_rad_s_rthz", .type = OT::kFloat, .default_toml = "",
     .meaning = "gyro angle random walk (default 0.002)", .min = 1e-6, .max = 1.0},
    {.key = "gyro_bias_walk_rad_s2_rthz", .type = OT::kFloat, .default_toml = "2e-5",
     .meaning = "gyro bias random walk (quaternion model)", .min = 0.0, .max = 1.0},
    {.key = "accel_noise_m_s2", .type = OT::kFloat, .default_toml = "",
     .meaning = "accelerometer noise incl. vibration (default 1.0 quaternion, 3.0 euler)", .min = 1e-4, .max = 100.0},
    {.key = "accel_dyn_gain", .type = OT::kFloat, .default_toml = "",
     .meaning = "extra accelerometer sigma per m/s^2 of | |f| - g | (default 3 quaternion, 10 euler)", .min = 0.0, .max = 1000.0},
    {.key = "accel_reject_m_s2", .type = OT::kFloat, .default_toml = "2.0",
     .meaning = "accelerometer update skipped when | |f| - g | exceeds this", .min = 0.01, .max = 100.0},
    {.key = "accel_lpf_tau_s", .type = OT::kFloat, .default_toml = "1.0",
     .meaning = "low-pass of the specific force in NED before the gravity update (quaternion; 0 = off)", .min = 0.0, .max = 100.0},
    {.key = "accel_gate_chi2", .type = OT::kFloat, .default_toml = "16.27",
     .meaning = "chi-square gate of the accelerometer innovation (3 dof)", .min = 0.1, .max = 1e9},
    {.key = "heading_noise_deg", .type = OT::kFloat, .default_toml = "28.6",
     .meaning = "magnetometer heading noise incl. slow disturbances (1 sigma)", .min = 0.01, .max = 180.0},
    {.key = "mag_gate_chi2", .type = OT::kFloat, .default_toml = "10.83",
     .meaning = "chi-square gate of the heading innovation (1 dof)", .min = 0.1, .max = 1e9},
    {.key = "mag_norm_tol", .type = OT::kFloat, .default_toml = "0.05",
     .meaning = "relative departure of |B| from the reference that rejects the magnetometer", .min = 0.001, .max = 10.0},
    {.key = "mag_dip_tol_deg", .type = OT::kFloat, .default_toml = "3.0",
     .meaning = "departure of the dip angle from the reference that rejects the magnetometer", .min = 0.1, .max = 90.0},
    {.key = "mag_reject_max_s", .type = OT::kFloat, .default_toml = "30.0",
     .meaning = "after this long disturbed, a learnt field reference is replaced", .min = 0.1, .max = 1e6},
    {.key = "declination_deg", .type = OT::kFloat, .default_toml = "",
     .meaning = "magnetic declination (default: the source's site, else 0)", .min = -180.0, .max = 180.0},
    {.key = "rest_gyro_deg_s", .type = OT::kFloat, .default_toml = "2.0",
     .meaning = "rest detection: largest low-passed turn rate", .min = 0.01, .max = 100.0},
    {.key = "rest_accel_m_s2", .type = OT::kFloat, .default_toml = "0.5",
     .meaning = "rest detection: largest accelerometer deviation from its low-passed value", .min = 0.001, .max = 20.0},
    {.key = "rest_time_s", .type = OT::kFloat, .default_toml = "1.5",
     .meaning = "rest detection: how long the test must hold", .min = 0.0, .max = 100.0},
};

enum class AttitudeModel { kQuaternion, kEuler };
enum class PositionModel { kNone, kSeed, kIns };

struct EkfConfig {
  AttitudeModel model = AttitudeModel::kQuaternion;
  PositionModel position = PositionModel::kIns;
  double nominal_dt_s = 0.01;
  attitude::MekfParams mekf{};
  attitude::EulerEkfParams euler{};
  Eigen::Vector3d site_field_ned_uT{kNaN, kNaN, kNaN};
};

EkfConfig read_config(const PluginConfig& cfg);

}  // namespace insd::ekf_plugin
