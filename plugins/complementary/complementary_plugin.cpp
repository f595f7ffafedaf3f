// The "complementary" estimator plugin: attitude::ComplementaryFilter (libs/attitude) behind the
// shared attitude adapter (plugins/common). All the filtering lives in the core; this file is its
// options and their translation into ComplementaryParams.
#include "insd/attitude/complementary_filter.hpp"
#include "insd/estimator_kit/attitude_estimator.hpp"
#include "insd/estimator_kit/attitude_options.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/option_view.hpp"
#include "insd/plugin.hpp"

namespace {

using insd::OptionSpec;
using insd::OptionType;

constexpr OptionSpec kOwnOptions[] = {
    {.key = "tau_accel_s", .type = OptionType::kFloat, .default_toml = "6.0",
     .meaning = "time constant of the accelerometer tilt correction", .min = 0.01, .max = 1000.0},
    {.key = "tau_mag_s", .type = OptionType::kFloat, .default_toml = "16.0",
     .meaning = "time constant of the magnetometer heading correction", .min = 0.01, .max = 1000.0},
    {.key = "accel_fade_m_s2", .type = OptionType::kFloat, .default_toml = "0.7",
     .meaning = "tilt gain fades to zero as | |f| - g | grows to this", .min = 0.01, .max = 50.0},
    {.key = "rate_fade_deg_s", .type = OptionType::kFloat, .default_toml = "573.0",
     .meaning = "tilt gain fades to zero as the turn rate grows to this", .min = 1.0, .max = 5000.0},
    {.key = "bias_tau_motion_s", .type = OptionType::kFloat, .default_toml = "24.0",
     .meaning = "integral action of the corrections on the gyro bias (4 x tau_accel_s: critically damped)", .min = 1.0, .max = 1e6},
    {.key = "bias_tau_rest_s", .type = OptionType::kFloat, .default_toml = "1.0",
     .meaning = "gyro bias time constant while at rest", .min = 0.01, .max = 1e4},
    {.key = "bias_max_deg_s", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "bound of the gyro bias estimate", .min = 0.0, .max = 100.0},
    {.key = "mag_heading_tol_deg", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "departure of the field's heading from the gyro's (plus its possible drift) that rejects the magnetometer", .min = 0.1, .max = 180.0},
    {.key = "mag_reject_max_s", .type = OptionType::kFloat, .default_toml = "60.0",
     .meaning = "after this long rejected, the field is re-acquired (at a reduced gain) as the new reference", .min = 0.1, .max = 1e6},
};

constexpr auto kOptions = insd::join_options(insd::estimator_kit::kAttitudeOptions, kOwnOptions);

class ComplementaryEstimator final : public insd::estimator_kit::AttitudeEstimator<insd::attitude::ComplementaryFilter> {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    using insd::navmath::deg_to_rad;
    const insd::Options o(cfg.options, kOptions);
    insd::attitude::ComplementaryParams p;
    insd::estimator_kit::read_attitude_options(o, cfg.site, p);
    p.tau_accel_s = o.number("tau_accel_s");
    p.tau_mag_s = o.number("tau_mag_s");
    p.accel_fade_m_s2 = o.number("accel_fade_m_s2");
    p.rate_fade_rad_s = deg_to_rad(o.number("rate_fade_deg_s"));
    p.bias_tau_motion_s = o.number("bias_tau_motion_s");
    p.bias_tau_rest_s = o.number("bias_tau_rest_s");
    p.bias_max_rad_s = deg_to_rad(o.number("bias_max_deg_s"));
    p.mag_heading_tol_rad = deg_to_rad(o.number("mag_heading_tol_deg"));
    p.mag_reject_max_s = o.number("mag_reject_max_s");
    // Only a multirotor's motors put a thrust-following field on the magnetometer.
    p.motor_field.enabled = cfg.site.vehicle == insd::VehicleKind::kMultirotor;
    setup(insd::attitude::ComplementaryFilter(p),
          {.name = "complementary", .nominal_dt_s = insd::estimator_kit::nominal_dt_s(o),
           .valid_after_gravity_alone = false});
    return insd::Status::ok();
  }
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, ComplementaryEstimator, "complementary", "1.0",
                     "quaternion complementary attitude filter with gyro-bias and rest detection",
                     kOptions)
