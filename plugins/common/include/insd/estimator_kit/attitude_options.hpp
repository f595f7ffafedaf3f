// The options every attitude estimator plugin declares alike (the shared fragment), and how they
// reach a core's parameters. A plugin joins the fragment with its own keys:
//
//   inline constexpr auto kOptions = insd::join_options(insd::estimator_kit::kAttitudeOptions, kOwn);
//
// and reads them with read_attitude_options(opts, cfg.site, params) into any libs/attitude core's
// Params (gravity_m_s2, mag.norm_tol, mag.dip_tol_rad, rest.*, declination_rad).
#pragma once

#include <cmath>

#include "insd/navmath/angles.hpp"
#include "insd/option_view.hpp"
#include "insd/options.hpp"
#include "insd/site_info.hpp"

namespace insd::estimator_kit {

inline constexpr OptionSpec kAttitudeOptions[] = {
    {.key = "imu_rate_hz", .type = OptionType::kFloat, .default_toml = "100.0",
     .meaning = "nominal IMU rate (sample time when timestamps are unusable)", .min = 1.0, .max = 10000.0},
    {.key = "gravity_m_s2", .type = OptionType::kFloat, .default_toml = "9.81",
     .meaning = "local gravity magnitude", .min = 9.7, .max = 9.9},
    {.key = "mag_norm_tol", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "relative departure of |B| from the reference that rejects the magnetometer", .min = 0.001, .max = 10.0},
    {.key = "mag_dip_tol_deg", .type = OptionType::kFloat, .default_toml = "3.0",
     .meaning = "departure of the dip angle from the reference that rejects the magnetometer", .min = 0.1, .max = 90.0},
    {.key = "declination_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "magnetic declination (default: the source's site, else 0)", .min = -180.0, .max = 180.0},
    {.key = "rest_gyro_deg_s", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "rest detection: largest low-passed turn rate", .min = 0.01, .max = 100.0},
    {.key = "rest_accel_m_s2", .type = OptionType::kFloat, .default_toml = "0.5",
     .meaning = "rest detection: largest accelerometer deviation from its low-passed value", .min = 0.001, .max = 20.0},
    {.key = "rest_time_s", .type = OptionType::kFloat, .default_toml = "1.5",
     .meaning = "rest detection: how long the test must hold", .min = 0.0, .max = 100.0},
};

// The sample time to use when a stream's timestamps are not (first sample, a gap, a step back).
inline double nominal_dt_s(const Options& o) { return 1.0 / o.number("imu_rate_hz"); }

// Writes the fragment's keys into a core's parameters. The declination, whose default depends on
// the site, resolves here: the option when given, else the source's site, else the core's own
// default (0).
template <class Params>
void read_attitude_options(const Options& o, const SiteInfo& site, Params& p) {
  using navmath::deg_to_rad;
  p.gravity_m_s2 = o.number("gravity_m_s2");
  p.mag.norm_tol = o.number("mag_norm_tol");
  p.mag.dip_tol_rad = deg_to_rad(o.number("mag_dip_tol_deg"));
  p.rest.gyro_max_rad_s = deg_to_rad(o.number("rest_gyro_deg_s"));
  p.rest.accel_dev_max_m_s2 = o.number("rest_accel_m_s2");
  p.rest.min_duration_s = o.number("rest_time_s");
  if (const auto d = o.maybe_number("declination_deg")) {
    p.declination_rad = deg_to_rad(*d);
  } else if (std::isfinite(site.declination_rad)) {
    p.declination_rad = site.declination_rad;
  }
}

}  // namespace insd::estimator_kit
