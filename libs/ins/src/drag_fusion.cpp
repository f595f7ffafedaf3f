#include "insd/ins/drag_fusion.hpp"

#include <algorithm>

#include "insd/navmath/rotation.hpp"

namespace insd::ins {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

Vector2d DragWindow::sample_var_m2_s4() const {
  if (n_ < 2) return Vector2d::Constant(1.0);  // one sample says nothing of its scatter
  const double n = static_cast<double>(n_);
  const Vector2d mean = sum_ / n;
  return ((sum_sq_ / n) - mean.cwiseAbs2()).cwiseMax(0.0) * (n / (n - 1.0));
}

Vector2d DragWindow::mean_var_m2_s4() const {
  return sample_var_m2_s4() / static_cast<double>(std::max(n_, 1));
}

Observation<2> observe_rotor_drag(const FullState& x) {
  Observation<2> o;
  const Matrix3d r_bn = x.nav.q_nb.toRotationMatrix().transpose();
  const Eigen::Vector2d& wind = x.wind_ne_m_s;
  const Vector3d air_n(x.nav.v_ned_m_s.x() - wind.x(), x.nav.v_ned_m_s.y() - wind.y(),
                       x.nav.v_ned_m_s.z());
  const Vector3d air_b = r_bn * air_n;
  const double k = x.drag_coeff_1_s;
  o.predicted = -k * air_b.head<2>() + x.accel_bias_m_s2.head<2>();
  // d(R^T a) = R^T skew(a) dtheta (observations.cpp); the wind enters air_n with a minus sign.
  const Matrix3d d_air_dtheta = r_bn * navmath::skew(air_n);
  o.h.block<2, 3>(0, kAtt) = -k * d_air_dtheta.topRows<2>();
  o.h.block<2, 3>(0, kVel) = -k * r_bn.topRows<2>();
  o.h.block<2, 2>(0, kWind) = k * r_bn.topLeftCorner<2, 2>();
  o.h.block<2, 1>(0, kDragCoeff) = -air_b.head<2>();
  o.h.block<2, 2>(0, kAccelBias) = Eigen::Matrix2d::Identity();
  return o;
}

UpdateResult update_rotor_drag(ErrorStateFilter& kf, const DragWindow& window,
                               double model_noise_m_s2, bool learn_coeff, double gate_scale) {
  Observation<2> o = observe_rotor_drag(kf.x);
  // On a tilted rotor plane part of body x/y is vertical, so f_xy also reads v_down, but through
  // the vertical air velocity, whose vertical wind (gusts, thermals) is not a state: the drag
  // says nothing of v_down that the barometer and GNSS do not say better, and a horizontal gust
  // the wind states have not followed yet would be taken for a vertical velocity (without a
  // barometer the vertical went 0.3 m beyond the raw GPS's on the tuning flights). Its column
  // is left out (v_down is still moved through its covariance with what the drag does read).
  o.h.block<2, 1>(0, kVel + 2).setZero();

  const Vector2d var =
      window.mean_var_m2_s4() + Vector2d::Constant(model_noise_m_s2 * model_noise_m_s2);
  const Eigen::Matrix2d r = var.asDiagonal();
  return kf.update<2>(window.mean_m_s2() - o.predicted, o.h, r, gate_scale,
                      learn_coeff ? -1 : kDragCoeff);
}

}  // namespace insd::ins
