#include "synthetic.hpp"

#include <algorithm>
#include <cmath>

#include "insd/ins/strapdown.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::ins::testing {

namespace wgs84 = navmath::wgs84;
using Eigen::Vector3d;

std::int64_t to_ns(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }

namespace {

NavSolution solution_of(const Kinematics& k) {
  NavSolution s;
  const wgs84::Geodetic g = wgs84::geodetic_from_ned(kTestOrigin, k.p_ned_m);
  s.lat_rad = g.lat_rad;
  s.lon_rad = g.lon_rad;
  s.alt_m = g.alt_m;
  s.v_ned_m_s = k.v_ned_m_s;
  s.q_nb = navmath::quat_from_euler(k.rpy_rad);
  return s;
}

}  // namespace

Trajectory move(double heading, double course, double rest_s, double a, double v_max, double roll,
                double pitch) {
  return [=](double t) {
    Kinematics k;
    k.rpy_rad = {roll, pitch, heading};
    const double tm = std::max(0.0, t - rest_s);
    const double t_acc = v_max / a;
    double s = 0.0, v = 0.0, acc = 0.0;
    if (tm < t_acc) {
      s = 0.5 * a * tm * tm;
      v = a * tm;
      acc = tm > 0.0 ? a : 0.0;
    } else {
      s = 0.5 * a * t_acc * t_acc + v_max * (tm - t_acc);
      v = v_max;
    }
    const Vector3d dir(std::cos(course), std::sin(course), 0.0);
    k.p_ned_m = s * dir;
    k.v_ned_m_s = v * dir;
    k.a_ned_m_s2 = acc * dir;
    return k;
  };
}

ImuSample imu_at(const Trajectory& traj, double t, const SensorErrors& err) {
  const Kinematics k = traj(t);
  const NavSolution s = solution_of(k);
  const EarthTerms e = earth_terms(s);
  const Eigen::Matrix3d r_bn = s.q_nb.toRotationMatrix().transpose();
  // v_dot = f_n + g_n - (2 w_ie + w_en) x v  =>  f_n = a - g + (2 w_ie + w_en) x v
  const Vector3d f_n = k.a_ned_m_s2 - e.g_n + (2.0 * e.w_ie_n + e.w_en_n).cross(k.v_ned_m_s);
  // Body rate: navigation frame's rotation plus the attitude's own change. Euler rates map to
  // body rates through the usual kinematic matrix (used here with small roll/pitch rates).
  const double r = k.rpy_rad.x(), p = k.rpy_rad.y();
  const Vector3d& d = k.rpy_rate_rad_s;
  const Vector3d w_nb_b(d.x() - std::sin(p) * d.z(),
                        std::cos(r) * d.y() + std::sin(r) * std::cos(p) * d.z(),
                        -std::sin(r) * d.y() + std::cos(r) * std::cos(p) * d.z());
  ImuSample out;
  out.t_ns = to_ns(t);
  out.accel_m_s2 = navmath::to_array(r_bn * f_n + err.accel_bias_m_s2);
  out.gyro_rad_s = navmath::to_array(r_bn * (e.w_ie_n + e.w_en_n) + w_nb_b + err.gyro_bias_rad_s);
  return out;
}

MagSample mag_at(const Trajectory& traj, double t, const Vector3d& field_ned_uT) {
  const Kinematics k = traj(t);
  MagSample m;
  m.t_ns = to_ns(t);
  m.mag_uT = navmath::to_array(navmath::quat_from_euler(k.rpy_rad).conjugate() * field_ned_uT);
  return m;
}

GnssFix fix_at(const Trajectory& traj, double t) {
  const Kinematics k = traj(t);
  const wgs84::Geodetic g = wgs84::geodetic_from_ned(kTestOrigin, k.p_ned_m);
  GnssFix f;
  f.t_ns = to_ns(t);
  f.lat_deg = navmath::rad_to_deg(g.lat_rad);
  f.lon_deg = navmath::rad_to_deg(g.lon_rad);
  f.alt_hae_m = g.alt_m;
  f.alt_msl_m = g.alt_m;
  f.speed_m_s = std::hypot(k.v_ned_m_s.x(), k.v_ned_m_s.y());
  f.course_deg = navmath::rad_to_deg(std::atan2(k.v_ned_m_s.y(), k.v_ned_m_s.x()));
  if (f.course_deg < 0.0) f.course_deg += 360.0;
  f.hdop = 0.9f;
  f.fix_type = FixType::k3D;
  f.gga_quality = 1;
  f.satellites = 9;
  f.flags = kGnssHasVelocity;
  return f;
}

}  // namespace insd::ins::testing
