#include "ekf_options.hpp"

#include <cmath>
#include <string>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::ekf_plugin {


namespace {

template <class P>
void read_common(const toml::table& o, const PluginConfig& cfg, P& p) {
  using navmath::deg_to_rad;
  p.gravity_m_s2 = o["gravity_m_s2"].value_or(p.gravity_m_s2);
  p.gyro_noise_rad_s_rthz = o["gyro_noise_rad_s_rthz"].value_or(p.gyro_noise_rad_s_rthz);
  p.accel_noise_m_s2 = o["accel_noise_m_s2"].value_or(p.accel_noise_m_s2);
  p.accel_dyn_gain = o["accel_dyn_gain"].value_or(p.accel_dyn_gain);
  p.accel_reject_m_s2 = o["accel_reject_m_s2"].value_or(p.accel_reject_m_s2);
  p.accel_gate_chi2 = o["accel_gate_chi2"].value_or(p.accel_gate_chi2);
  p.heading_noise_rad = deg_to_rad(o["heading_noise_deg"].value_or(navmath::rad_to_deg(p.heading_noise_rad)));
  p.mag_gate_chi2 = o["mag_gate_chi2"].value_or(p.mag_gate_chi2);
  p.mag.norm_tol = o["mag_norm_tol"].value_or(p.mag.norm_tol);
  p.mag.dip_tol_rad = deg_to_rad(o["mag_dip_tol_deg"].value_or(navmath::rad_to_deg(p.mag.dip_tol_rad)));
  p.mag.reject_max_s = o["mag_reject_max_s"].value_or(p.mag.reject_max_s);
  p.rest.gyro_max_rad_s = deg_to_rad(o["rest_gyro_deg_s"].value_or(navmath::rad_to_deg(p.rest.gyro_max_rad_s)));
  p.rest.accel_dev_max_m_s2 = o["rest_accel_m_s2"].value_or(p.rest.accel_dev_max_m_s2);
  p.rest.min_duration_s = o["rest_time_s"].value_or(p.rest.min_duration_s);
  if (auto d = o["declination_deg"].value<double>()) {
    p.declination_rad = deg_to_rad(*d);
  } else if (std::isfinite(cfg.site.declination_rad)) {
    p.declination_rad = cfg.site.declination_rad;
  }
}

}  // namespace

EkfConfig read_config(const PluginConfig& cfg) {
  const toml::table& o = cfg.options;
  EkfConfig c;
  c.model = o["attitude_model"].value_or(std::string("quaternion")) == "euler" ? AttitudeModel::kEuler
                                                                              : AttitudeModel::kQuaternion;
  const std::string position = o["position_model"].value_or(std::string("ins"));
  c.position = position == "none" ? PositionModel::kNone : position == "seed" ? PositionModel::kSeed : PositionModel::kIns;
  c.nominal_dt_s = 1.0 / o["imu_rate_hz"].value_or(100.0);
  read_common(o, cfg, c.mekf);
  read_common(o, cfg, c.euler);
  c.mekf.bias_walk_rad_s2_rthz = o["gyro_bias_walk_rad_s2_rthz"].value_or(c.mekf.bias_walk_rad_s2_rthz);
  c.mekf.accel_lpf_tau_s = o["accel_lpf_tau_s"].value_or(c.mekf.accel_lpf_tau_s);
  c.site_field_ned_uT = navmath::to_eigen(cfg.site.field_ned_uT);
  return c;
}

}  // namespace insd::ekf_plugin
