// First-order high-pass filter (RC form), per axis: y[k] = a (y[k-1] + x[k] - x[k-1]),
// a = tau / (tau + dt), tau = 1 / (2 pi f_c). The seed uses it to strip the static part of the
// acceleration and the residual drift of the integrated velocity (section 2.2).
#pragma once

#include <numbers>

#include <Eigen/Core>

namespace insd::ins {

class HighPass3 {
 public:
  void set_cutoff(double cutoff_hz) { tau_s_ = 1.0 / (2.0 * std::numbers::pi * cutoff_hz); }
  void reset() { started_ = false; }
  const Eigen::Vector3d& update(const Eigen::Vector3d& x, double dt_s) {
    if (!started_) {  // start from a steady input: no step response at switch-on
      x_prev_ = x;
      y_.setZero();
      started_ = true;
      return y_;
    }
    const double a = tau_s_ / (tau_s_ + dt_s);
    y_ = a * (y_ + x - x_prev_);
    x_prev_ = x;
    return y_;
  }
  const Eigen::Vector3d& value() const { return y_; }

 private:
  double tau_s_ = 1.0;
  bool started_ = false;
  Eigen::Vector3d x_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d y_ = Eigen::Vector3d::Zero();
};

}  // namespace insd::ins
