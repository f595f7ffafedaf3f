#include "insd/ins/gravity_averager.hpp"

#include <algorithm>
#include <cmath>

namespace insd::ins {

using Eigen::Vector3d;

void GravityAverager::add_imu(const Vector3d& gyro, const Vector3d& accel, double dt,
                              const Vector3d& gyro_bias) {
  now_.f_sum += accel;
  now_.f_sq_sum += accel.cwiseAbs2();
  now_.w_sum += gyro - gyro_bias;
  now_.w_sq_sum += (gyro - gyro_bias).cwiseAbs2();
  ++now_.n;
  now_.t_s += dt;
  if (now_.t_s >= thr_.window_s) close_block();
}

void GravityAverager::add_mag(const Vector3d& mag_b) {
  now_.m_sum += mag_b;
  ++now_.n_mag;
}

void GravityAverager::close_block() {
  const Block b = now_;
  now_ = Block{};
  const double n = static_cast<double>(b.n);
  const Vector3d f = b.f_sum / n;
  const Vector3d w = b.w_sum / n;
  // The mean's own noise: the vibration's per-sample variance over the samples averaged (a
  // sine averages out faster than that; white noise exactly so).
  const Vector3d var = (b.f_sq_sum / n - f.cwiseAbs2()).cwiseMax(0.0);
  const double mean_sd = std::sqrt(var.sum() / n);
  const bool passes = w.norm() <= thr_.max_rate_rad_s &&
                      std::abs(f.norm() - g_m_s2_) <= thr_.max_norm_error_m_s2;
  steady_ = false;
  if (passes && have_last_) {
    const double n_last = static_cast<double>(last_.n);
    const Vector3d f_last = last_.f_sum / n_last;
    const Vector3d var_last = (last_.f_sq_sum / n_last - f_last.cwiseAbs2()).cwiseMax(0.0);
    const double both_sd = std::sqrt(mean_sd * mean_sd + var_last.sum() / n_last);
    const double shift = (f - f_last).norm();
    if (shift <= thr_.max_shift_m_s2 + 3.0 * both_sd) {
      steady_ = true;
      f_mean_ = (b.f_sum + last_.f_sum) / (n + n_last);
      w_mean_ = (b.w_sum + last_.w_sum) / (n + n_last);
      rate_rad_s_ = w_mean_.norm();
      const Vector3d w_var = ((b.w_sq_sum + last_.w_sq_sum) / (n + n_last) - w_mean_.cwiseAbs2()).cwiseMax(0.0);
      w_mean_sd_ = std::sqrt(w_var.maxCoeff() / (n + n_last));
      tilt_sigma_rad_ = std::hypot(shift, both_sd) / g_m_s2_;
      // White noise of density d has a per-sample variance d^2 / dt: d = sigma sqrt(dt).
      noise_density_ = std::sqrt(std::max(var.maxCoeff(), var_last.maxCoeff()) * (b.t_s + last_.t_s) /
                                 (n + n_last));
      mag_seen_ = b.n_mag + last_.n_mag > 0;
      if (mag_seen_) m_mean_ = (b.m_sum + last_.m_sum) / static_cast<double>(b.n_mag + last_.n_mag);
    }
  }
  last_ = b;
  have_last_ = passes;
}

}  // namespace insd::ins
