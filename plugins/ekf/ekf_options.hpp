// The ekf plugin's declared options, and their translation into the cores' parameter structs.
#pragma once

#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"
#include "insd/estimator_kit/attitude_options.hpp"
#include "insd/estimator_kit/attitude_with_position.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/ins/seed_position.hpp"
#include "insd/option_view.hpp"
#include "insd/options.hpp"

namespace insd::ekf_plugin {

using OT = OptionType;

// Not constexpr: the nested [estimator.ekf.ins] / [estimator.ekf.seed] tables take their option
// lists from libs/ins, which owns them (initialised when the plugin is loaded).
inline const OptionSpec kOwnOptions[] = {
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
    {.key = "gyro_noise_rad_s_rthz", .type = OT::kFloat, .default_toml = "",
     .meaning = "gyro angle random walk (default 0.002)", .min = 1e-6, .max = 1.0},
    {.key = "gyro_bias_walk_rad_s2_rthz", .type = OT::kFloat, .default_toml = "2e-5",
     .meaning = "gyro bias random walk (quaternion model)", .min = 0.0, .max = 1.0},
    {.key = "gyro_scale_sigma", .type = OT::kFloat, .default_toml = "",
     .meaning = "gyro scale-factor error, 1 sigma (fraction; quaternion model): attitude variance "
                "grows by its square per radian turned; default from the source's imu_model "
                "(itg3200-adxl345 0.02: the ITG-3200's +-6 % sensitivity tolerance as 3 sigma), "
                "else 0 (a calibrated IMU)", .min = 0.0, .max = 0.5},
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
    {.key = "mag_reject_max_s", .type = OT::kFloat, .default_toml = "30.0",
     .meaning = "after this long disturbed, a learnt field reference is replaced", .min = 0.1, .max = 1e6},
};

inline const auto kOptions = join_options(kOwnOptions, estimator_kit::kAttitudeOptions);

// The attitude core: "quaternion" (attitude::Mekf) or "euler" (attitude::EulerEkf).
bool euler_model(const Options& o);
estimator_kit::PositionModel position_model(const Options& o);

// The keys of the model-dependent defaults (noise, dynamic gain) are declared with none: given,
// they win; absent, each core keeps its own documented default.
void read_params(const Options& o, const SiteInfo& site, attitude::MekfParams& p);
void read_params(const Options& o, const SiteInfo& site, attitude::EulerEkfParams& p);

}  // namespace insd::ekf_plugin
