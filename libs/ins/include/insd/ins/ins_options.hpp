// The declared options of position_model = "ins" (key, type, range, default, meaning), the table
// the runtime validates configs against, and their reading into InsParams through the options
// view (defaults from the declaration alone).
#pragma once

#include <toml++/toml.h>

#include "insd/ins/ins_params.hpp"
#include "insd/options.hpp"
#include "insd/site_info.hpp"
#include "insd/status.hpp"

namespace insd::ins {

// The declared options of position_model = "ins".
insd::OptionTable ins_options();

// Reads `t` through the options view (insd::Options): every value is the given one or the declared
// default, so the defaults exist once, in ins_options.cpp's table. The runtime has validated the
// table against that declaration (types, ranges, choices); nothing is checked again here (a
// table built in code is the caller's to get right; a key of the wrong type throws OptionError).
// The site decides what is left to it: the vehicle the motion models at "auto" (nhc,
// course_heading: a ground vehicle; drag: a multirotor) and the rotor vibration (a multirotor's);
// the IMU chip (imu_model, unless the option names one) the noise options not given
// (imu_noise_presets.hpp; none named: the ADIS16405's, the declared default). A chip with no
// preset is an error naming the valid ones.
insd::Status load_ins_params(const toml::table& t, const insd::SiteInfo& site, InsParams& p);
// The same for a site that names no chip.
insd::Status load_ins_params(const toml::table& t, insd::VehicleKind vehicle, InsParams& p);

// The rest detector's options, declared once for every model that detects rest (ins, seed).
inline constexpr insd::OptionSpec kRestWindowOption{
    .key = "rest_window_s", .type = insd::OptionType::kFloat, .default_toml = "0.5",
    .meaning = "averaging window of the rest detector (s)", .min = 0.05, .max = 10.0};
inline constexpr insd::OptionSpec kRestGyroStdOption{
    .key = "rest_gyro_std_rad_s", .type = insd::OptionType::kFloat, .default_toml = "0.02",
    .meaning = "gyro spread below which the IMU looks at rest (rad/s)", .min = 1e-5, .max = 1.0};
inline constexpr insd::OptionSpec kRestAccelStdOption{
    .key = "rest_accel_std_m_s2", .type = insd::OptionType::kFloat, .default_toml = "0.15",
    .meaning = "accelerometer spread below which the IMU looks at rest (m/s^2)", .min = 1e-4,
    .max = 5.0};

}  // namespace insd::ins
