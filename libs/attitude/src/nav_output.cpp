#include "insd/attitude/nav_output.hpp"

#include <algorithm>

#include "insd/navmath/rotation.hpp"

namespace insd::attitude {

void fill_attitude(NavState& out, const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& rate_rad_s,
                   const Eigen::Vector3d& gyro_bias_rad_s) {
  Eigen::Quaterniond q = q_nb.normalized();
  // One sign convention for the output: non-negative scalar part.
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  out.q_nb = navmath::to_array(q);
  out.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
  out.rate_rad_s = navmath::to_array(rate_rad_s);
  out.gyro_bias_rad_s = navmath::to_array(gyro_bias_rad_s);
}

void set_estimator_name(NavState& out, std::string_view name) {
  const std::size_t n = std::min<std::size_t>(name.size(), kEstimatorNameLen - 1);
  std::copy_n(name.data(), n, out.estimator);
  std::fill(out.estimator + n, out.estimator + kEstimatorNameLen, '\0');
}

double SampleClock::step(std::int64_t t_ns, double nominal_dt_s, double max_dt_s) {
  if (!primed) {
    primed = true;
    last_t_ns = t_ns;
    return nominal_dt_s;
  }
  if (t_ns <= last_t_ns) return -1.0;
  const double dt_s = static_cast<double>(t_ns - last_t_ns) * 1e-9;
  last_t_ns = t_ns;
  return dt_s > max_dt_s ? nominal_dt_s : dt_s;
}

}  // namespace insd::attitude
