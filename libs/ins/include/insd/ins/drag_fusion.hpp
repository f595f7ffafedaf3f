// Rotor drag of a multirotor as a measurement of its velocity through the air (the model PX4's
// EKF2 fuses with EKF2_DRAG_CTRL). A rotor moving edgewise through the air tilts its thrust
// against the motion (momentum drag), so the accelerometer's body-horizontal specific force is
//
//   f_xy = -k (R^T (v - w))_xy + b_a,xy      (body FRD; v over ground, w the wind, both NED)
//
// with k the drag coefficient (1/s, 0.1-0.5 for small multirotors). Thrust is along body z and
// never enters f_xy, so f_xy does not depend on the tilt: it is airspeed alone. With the wind
// (north, east) and k as states, learnt while GNSS holds the velocity, the same measurement holds
// the velocity during a GNSS outage. The vertical wind is not a state (the update leaves v_down out).
//
// The accelerometer is averaged over a window (the rotors' vibration is metres per second squared
// at the sample rate), and the window's own scatter sets part of the measurement noise.
#pragma once

#include <Eigen/Core>

#include "insd/ins/error_state_filter.hpp"
#include "insd/ins/observations.hpp"

namespace insd::ins {

// The mean of the body-horizontal specific force over a window, and its standard error.
class DragWindow {
 public:
  void add(const Eigen::Vector3d& accel_m_s2) {
    sum_ += accel_m_s2.head<2>();
    sum_sq_ += accel_m_s2.head<2>().cwiseAbs2();
    ++n_;
  }
  void clear() { *this = DragWindow{}; }
  int count() const { return n_; }
  Eigen::Vector2d mean_m_s2() const { return sum_ / n_; }
  // Variance of one sample per axis (the scatter about the window's mean).
  Eigen::Vector2d sample_var_m2_s4() const;
  // Variance of the mean per axis (the samples' scatter over n; vibration makes them independent
  // enough at 100-1000 Hz for this to be the right order).
  Eigen::Vector2d mean_var_m2_s4() const;

 private:
  Eigen::Vector2d sum_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d sum_sq_ = Eigen::Vector2d::Zero();
  int n_ = 0;
};

// The body-horizontal specific force the state predicts (accelerometer bias included) and its
// Jacobian.
Observation<2> observe_rotor_drag(const FullState& x);

// One drag update from a window's mean specific force (never on v_down directly: see the .cpp); model_noise_m_s2 is the 1-sigma of what
// the model misses (gusts, the drag's non-linear part). learn_coeff: let the update move the drag
// coefficient. In a hover the drag is k times the wind alone, and k, the wind and the bias trade
// off freely; k is learnt from how the drag changes with the speed over ground, so only in motion.
// The gate is wide (gate_scale x the 99.99 % chi-square): in an outage the drag is the only
// witness of the velocity, and refusing it because the INS has drifted would let it drift on.
UpdateResult update_rotor_drag(ErrorStateFilter& kf, const DragWindow& window,
                               double model_noise_m_s2, bool learn_coeff, double gate_scale);

}  // namespace insd::ins
