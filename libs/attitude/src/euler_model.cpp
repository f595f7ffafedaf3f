#include "insd/attitude/euler_model.hpp"

#include <cmath>

namespace insd::attitude::euler_model {

Eigen::Vector3d euler_rates(const Eigen::Vector3d& e, const Eigen::Vector3d& w) {
  return euler_rates_jacobian_rate(e) * w;
}

Eigen::Matrix3d euler_rates_jacobian_rate(const Eigen::Vector3d& e) {
  const double sp = std::sin(e.x()), cp = std::cos(e.x());
  const double tt = std::tan(e.y()), sec = 1.0 / std::cos(e.y());
  Eigen::Matrix3d g;
  g << 1.0, sp * tt, cp * tt,  //
      0.0, cp, -sp,            //
      0.0, sp * sec, cp * sec;
  return g;
}

Eigen::Matrix3d euler_rates_jacobian_state(const Eigen::Vector3d& e, const Eigen::Vector3d& w) {
  const double q = w.y(), r = w.z();
  const double sp = std::sin(e.x()), cp = std::cos(e.x());
  const double st = std::sin(e.y()), ct = std::cos(e.y());
  const double tt = st / ct, c2 = ct * ct;
  const double a = q * sp + r * cp;  // appears in every theta derivative
  Eigen::Matrix3d f;
  f << (q * cp - r * sp) * tt, a / c2, 0.0,  //
      -q * sp - r * cp, 0.0, 0.0,            //
      (q * cp - r * sp) / ct, a * st / c2, 0.0;
  return f;
}

Eigen::Vector3d rk4_step(const Eigen::Vector3d& e, const Eigen::Vector3d& w, double h) {
  const Eigen::Vector3d k1 = euler_rates(e, w);
  const Eigen::Vector3d k2 = euler_rates(e + 0.5 * h * k1, w);
  const Eigen::Vector3d k3 = euler_rates(e + 0.5 * h * k2, w);
  const Eigen::Vector3d k4 = euler_rates(e + h * k3, w);
  return e + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);  // eq. (2)
}

Eigen::Vector3d specific_force_at_rest(const Eigen::Vector3d& e, double g) {
  const double sp = std::sin(e.x()), cp = std::cos(e.x());
  const double st = std::sin(e.y()), ct = std::cos(e.y());
  return {g * st, -g * ct * sp, -g * ct * cp};
}

Eigen::Matrix3d specific_force_jacobian(const Eigen::Vector3d& e, double g) {
  const double sp = std::sin(e.x()), cp = std::cos(e.x());
  const double st = std::sin(e.y()), ct = std::cos(e.y());
  Eigen::Matrix3d h;
  h << 0.0, g * ct, 0.0,            //
      -g * ct * cp, g * st * sp, 0.0,  //
      g * ct * sp, g * st * cp, 0.0;
  return h;
}

double tilt_compensated_heading(double roll, double pitch, const Eigen::Vector3d& m) {
  const double sp = std::sin(roll), cp = std::cos(roll);
  const double st = std::sin(pitch), ct = std::cos(pitch);
  // The field levelled by Ry(pitch) Rx(roll): its horizontal part in the yaw-only frame.
  const double x_h = ct * m.x() + st * (sp * m.y() + cp * m.z());  // eq. (7), ZYX form
  const double y_h = cp * m.y() - sp * m.z();                      // eq. (8), ZYX form
  return std::atan2(-y_h, x_h);                                    // eq. (9), with its quadrant
}

}  // namespace insd::attitude::euler_model
