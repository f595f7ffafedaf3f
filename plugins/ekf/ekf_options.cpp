#include "ekf_options.hpp"

#include <string_view>

#include "insd/imu_noise_presets.hpp"
#include "insd/navmath/angles.hpp"

namespace insd::ekf_plugin {

namespace {

// What both EKF models read alike beyond the shared attitude fragment.
template <class P>
void read_ekf_common(const Options& o, const SiteInfo& site, P& p) {
  using navmath::deg_to_rad;
  estimator_kit::read_attitude_options(o, site, p);
  p.gyro_noise_rad_s_rthz = o.maybe_number("gyro_noise_rad_s_rthz").value_or(p.gyro_noise_rad_s_rthz);
  p.accel_noise_m_s2 = o.maybe_number("accel_noise_m_s2").value_or(p.accel_noise_m_s2);
  p.accel_dyn_gain = o.maybe_number("accel_dyn_gain").value_or(p.accel_dyn_gain);
  p.accel_reject_m_s2 = o.number("accel_reject_m_s2");
  p.accel_gate_chi2 = o.number("accel_gate_chi2");
  p.heading_noise_rad = deg_to_rad(o.number("heading_noise_deg"));
  p.mag_gate_chi2 = o.number("mag_gate_chi2");
  p.mag.reject_max_s = o.number("mag_reject_max_s");
}

}  // namespace

bool euler_model(const Options& o) { return o.text("attitude_model") == "euler"; }

estimator_kit::PositionModel position_model(const Options& o) {
  using estimator_kit::PositionModel;
  const std::string m = o.text("position_model");
  return m == "none" ? PositionModel::kNone : m == "seed" ? PositionModel::kSeed : PositionModel::kIns;
}

void read_params(const Options& o, const SiteInfo& site, attitude::MekfParams& p) {
  read_ekf_common(o, site, p);
  p.bias_walk_rad_s2_rthz = o.number("gyro_bias_walk_rad_s2_rthz");
  p.gyro_scale_sigma = o.maybe_number("gyro_scale_sigma").value_or(insd::gyro_scale_sigma_of(site.imu_model));
  p.accel_lpf_tau_s = o.number("accel_lpf_tau_s");
}

void read_params(const Options& o, const SiteInfo& site, attitude::EulerEkfParams& p) { read_ekf_common(o, site, p); }

}  // namespace insd::ekf_plugin
