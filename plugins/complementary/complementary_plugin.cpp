// The "complementary" estimator plugin: adapts attitude::ComplementaryFilter to the runtime
// (options, timestamps, NavState). All the filtering lives in libs/attitude.
#include <cmath>

#include "insd/attitude/complementary_filter.hpp"
#include "insd/attitude/nav_output.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/plugin.hpp"

namespace {

using insd::OptionSpec;
using insd::OptionType;

constexpr OptionSpec kOptions[] = {
    {.key = "imu_rate_hz", .type = OptionType::kFloat, .default_toml = "100.0",
     .meaning = "nominal IMU rate (sample time when timestamps are unusable)", .min = 1.0, .max = 10000.0},
    {.key = "gravity_m_s2", .type = OptionType::kFloat, .default_toml = "9.81",
     .meaning = "local gravity magnitude", .min = 9.7, .max = 9.9},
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
    {.key = "mag_norm_tol", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "relative departure of |B| from the reference that rejects the magnetometer", .min = 0.001, .max = 10.0},
    {.key = "mag_dip_tol_deg", .type = OptionType::kFloat, .default_toml = "3.0",
     .meaning = "departure of the dip angle from the reference that rejects the magnetometer", .min = 0.1, .max = 90.0},
    {.key = "mag_heading_tol_deg", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "departure of the field's heading from the gyro's (plus its possible drift) that rejects the magnetometer", .min = 0.1, .max = 180.0},
    {.key = "mag_reject_max_s", .type = OptionType::kFloat, .default_toml = "60.0",
     .meaning = "after this long rejected, the field is re-acquired (at a reduced gain) as the new reference", .min = 0.1, .max = 1e6},
    {.key = "declination_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "magnetic declination (default: the source's site, else 0)", .min = -180.0, .max = 180.0},
    {.key = "rest_gyro_deg_s", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "rest detection: largest low-passed turn rate", .min = 0.01, .max = 100.0},
    {.key = "rest_accel_m_s2", .type = OptionType::kFloat, .default_toml = "0.5",
     .meaning = "rest detection: largest accelerometer deviation from its low-passed value", .min = 0.001, .max = 20.0},
    {.key = "rest_time_s", .type = OptionType::kFloat, .default_toml = "1.5",
     .meaning = "rest detection: how long the test must hold", .min = 0.0, .max = 100.0},
};

// Without a magnetometer sample for this long, heading is free-running.
constexpr std::int64_t kMagTimeout_ns = 1'000'000'000;

class ComplementaryEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    using insd::navmath::deg_to_rad;
    const auto& o = cfg.options;
    insd::attitude::ComplementaryParams p;
    nominal_dt_s_ = 1.0 / o["imu_rate_hz"].value_or(100.0);
    p.gravity_m_s2 = o["gravity_m_s2"].value_or(p.gravity_m_s2);
    p.tau_accel_s = o["tau_accel_s"].value_or(p.tau_accel_s);
    p.tau_mag_s = o["tau_mag_s"].value_or(p.tau_mag_s);
    p.accel_fade_m_s2 = o["accel_fade_m_s2"].value_or(p.accel_fade_m_s2);
    p.rate_fade_rad_s = deg_to_rad(o["rate_fade_deg_s"].value_or(573.0));
    p.bias_tau_motion_s = o["bias_tau_motion_s"].value_or(p.bias_tau_motion_s);
    p.bias_tau_rest_s = o["bias_tau_rest_s"].value_or(p.bias_tau_rest_s);
    p.bias_max_rad_s = deg_to_rad(o["bias_max_deg_s"].value_or(5.0));
    p.mag.norm_tol = o["mag_norm_tol"].value_or(p.mag.norm_tol);
    p.mag.dip_tol_rad = deg_to_rad(o["mag_dip_tol_deg"].value_or(3.0));
    p.mag_heading_tol_rad = deg_to_rad(o["mag_heading_tol_deg"].value_or(10.0));
    p.mag_reject_max_s = o["mag_reject_max_s"].value_or(p.mag_reject_max_s);
    p.rest.gyro_max_rad_s = deg_to_rad(o["rest_gyro_deg_s"].value_or(2.0));
    p.rest.accel_dev_max_m_s2 = o["rest_accel_m_s2"].value_or(p.rest.accel_dev_max_m_s2);
    p.rest.min_duration_s = o["rest_time_s"].value_or(p.rest.min_duration_s);
    if (auto d = o["declination_deg"].value<double>()) {
      p.declination_rad = deg_to_rad(*d);
    } else if (std::isfinite(cfg.site.declination_rad)) {
      p.declination_rad = cfg.site.declination_rad;
    }
    filter_ = insd::attitude::ComplementaryFilter(p);
    return insd::Status::ok();
  }

  void on_imu(const insd::ImuSample& s) override {
    if ((s.flags & insd::kImuGyroValid) == 0) return;
    const double dt_s = imu_clock_.step(s.t_ns, nominal_dt_s_, 0.5);
    if (dt_s <= 0.0) return;  // out of order: dropped
    last_imu_t_ns_ = s.t_ns;
    const Eigen::Vector3d gyro = insd::navmath::to_eigen(s.gyro_rad_s);
    if ((s.flags & insd::kImuAccelValid) != 0 && (s.flags & insd::kImuAccelSaturated) == 0) {
      filter_.update_imu(gyro, insd::navmath::to_eigen(s.accel_m_s2), dt_s);
    } else {
      filter_.update_gyro(gyro, dt_s);
    }
  }

  void on_mag(const insd::MagSample& s) override {
    if ((s.flags & insd::kMagValid) == 0 || (s.flags & insd::kMagSaturated) != 0) return;
    const double dt_s = mag_clock_.step(s.t_ns, nominal_dt_s_, 1.0);
    if (dt_s <= 0.0) return;
    last_mag_t_ns_ = s.t_ns;
    filter_.update_mag(insd::navmath::to_eigen(s.mag_uT), dt_s);
  }

  void on_gnss(const insd::GnssFix&) override {}

  void output(insd::NavState& out) const override {
    const auto& st = filter_.state();
    const auto& h = st.health;
    insd::attitude::fill_attitude(out, st.q_nb, st.rate_rad_s, st.gyro_bias_rad_s);
    out.t_ns = last_imu_t_ns_;
    insd::attitude::set_estimator_name(out, "complementary");
    const bool mag_fresh = last_mag_t_ns_ != 0 && last_imu_t_ns_ - last_mag_t_ns_ < kMagTimeout_ns;
    std::uint32_t health = 0;
    if (h.initialising) health |= insd::kHealthInitialising;
    if (h.accel_rejected) health |= insd::kHealthAccelRejected;
    if (h.accel_down_weighted) health |= insd::kHealthAccelDownWeighted;
    if (h.mag_rejected) health |= insd::kHealthMagRejected;
    if (h.mag_disturbed) health |= insd::kHealthMagDisturbed;
    if (h.at_rest) health |= insd::kHealthAtRest;
    if (!mag_fresh || !h.heading_initialised) health |= insd::kHealthNoMag;
    out.health = health;
    out.validity = 0;
    if (!h.initialising) out.validity |= insd::kNavAttitudeValid;
    if (!h.initialising && h.heading_initialised && mag_fresh) out.validity |= insd::kNavHeadingValid;
    // A complementary filter has no covariance: say so rather than invent one.
    out.att_var_rad2 = insd::kNaN3;
    out.gyro_bias_var = insd::kNaN3;
    out.accel_test_ratio = std::numeric_limits<float>::quiet_NaN();
    out.mag_test_ratio = std::numeric_limits<float>::quiet_NaN();
  }

  void reinitialise(const insd::NavState& from) override {
    const Eigen::Quaterniond q = insd::navmath::to_eigen(from.q_nb);
    Eigen::Vector3d bias = insd::navmath::to_eigen(from.gyro_bias_rad_s);
    if (!bias.allFinite()) bias.setZero();
    if (q.coeffs().allFinite() && q.norm() > 0.5) {
      filter_.reset_to(q, bias);
    } else {
      filter_.reset();
    }
  }

  // State persistence: the gyro bias and the learnt field reference.
  bool export_state(insd::EstimatorState& out) const override {
    const auto& st = filter_.state();
    if (st.health.initialising && !imported_) return false;
    out = insd::EstimatorState{};
    out.t_ns = last_imu_t_ns_;
    out.gyro_bias_rad_s = insd::navmath::to_array(st.gyro_bias_rad_s);
    out.valid = insd::kStateGyroBias;
    if (st.mag_gate.valid) {
      out.mag_ref_norm_uT = st.mag_gate.ref_norm_uT;
      out.mag_ref_dip_rad = st.mag_gate.ref_dip_rad;
      out.valid |= insd::kStateMagReference;
    }
    return true;
  }

  bool import_state(const insd::EstimatorState& saved) override {
    if ((saved.valid & insd::kStateGyroBias) == 0) return false;
    auto st = filter_.state();
    st.gyro_bias_rad_s = insd::navmath::to_eigen(saved.gyro_bias_rad_s);
    if (saved.valid & insd::kStateMagReference) {
      st.mag_gate.ref_norm_uT = saved.mag_ref_norm_uT;
      st.mag_gate.ref_dip_rad = saved.mag_ref_dip_rad;
      st.mag_gate.valid = true;
    }
    filter_.set_state(st);
    imported_ = true;
    return true;
  }

 private:
  insd::attitude::ComplementaryFilter filter_;
  insd::attitude::SampleClock imu_clock_;
  insd::attitude::SampleClock mag_clock_;
  double nominal_dt_s_ = 0.01;
  std::int64_t last_imu_t_ns_ = 0;
  std::int64_t last_mag_t_ns_ = 0;
  bool imported_ = false;  // started from a saved state: worth saving again from the start
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, ComplementaryEstimator, "complementary", "1.0",
                     "quaternion complementary attitude filter with gyro-bias and rest detection",
                     kOptions)
