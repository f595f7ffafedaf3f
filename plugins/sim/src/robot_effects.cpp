#include "insd/sim/robot_effects.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "insd/navmath/angles.hpp"
#include "option_reader.hpp"

namespace insd::sim {

Status parse_windows(const toml::node* node, const char* key, TimeWindows& out) {
  out.clear();
  if (node == nullptr || !node->is_array()) return Status::ok();
  for (const toml::node& pair : *node->as_array()) {
    const toml::array* a = pair.as_array();
    if (a == nullptr || a->size() != 2) return Status::error(std::string(key) + ": expected [[start_s, end_s], ...]");
    const double start = as_number(a->get(0)), end = as_number(a->get(1));
    if (!(end > start)) return Status::error(std::string(key) + ": each window needs end_s > start_s");
    out.emplace_back(start, end);
  }
  return Status::ok();
}

RotorEffectParams read_rotor_effects(const OptionReader& o) {
  const double deg = navmath::kDegToRad;
  RotorEffectParams p;
  p.rotor_hz_hover = o.number("rotor_hz_hover");
  p.accel_sine_rms_m_s2 = o.vec3("vibration_accel_rms_m_s2");
  p.gyro_sine_rms_rad_s = o.vec3("vibration_gyro_rms_deg_s") * deg;
  p.accel_noise_m_s2 = o.number("vibration_accel_noise_m_s2");
  p.gyro_noise_rad_s = o.number("vibration_gyro_noise_deg_s") * deg;
  p.motor_field_uT = o.vec3("motor_field_uT");
  p.lpf_hz = o.number("imu_lpf_hz");
  return p;
}

Status configure_robot_effects(const OptionReader& o, RobotEffectSettings& out) {
  out.motors = read_rotor_effects(o);
  const RotorEffectParams& m = out.motors;
  if (!m.accel_sine_rms_m_s2.allFinite() || !m.gyro_sine_rms_rad_s.allFinite()) {
    return Status::error("vibration_accel_rms_m_s2 / vibration_gyro_rms_deg_s: expected 3 numbers");
  }
  out.vibrating = m.accel_sine_rms_m_s2.squaredNorm() > 0.0 || m.gyro_sine_rms_rad_s.squaredNorm() > 0.0 ||
                  m.accel_noise_m_s2 > 0.0 || m.gyro_noise_rad_s > 0.0;
  if (Status st = parse_windows(o.node("gps_outages"), "gps_outages", out.gps_outages_s); !st) return st;
  if (Status st = parse_windows(o.node("magnet_passes"), "magnet_passes", out.magnet_passes_s); !st) return st;
  out.magnet_field_ned_uT = o.vec3("magnet_field_ned_uT");
  if (!out.magnet_field_ned_uT.allFinite()) return Status::error("magnet_field_ned_uT: expected 3 numbers");
  return Status::ok();
}

Eigen::Vector3d RobotEffectSettings::magnet_ned_uT(double t_s) const {
  for (const auto& [start, end] : magnet_passes_s) {
    if (t_s >= start && t_s < end) {
      const double s = std::sin(std::numbers::pi * (t_s - start) / (end - start));
      return s * s * magnet_field_ned_uT;
    }
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace insd::sim
