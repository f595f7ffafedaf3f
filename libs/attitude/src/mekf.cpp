#include "insd/attitude/mekf.hpp"

#include <algorithm>
#include <cmath>

#include "insd/attitude/alignment.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::attitude {

namespace {
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// The Joseph form P <- (I - K H) P (I - K H)^T + K R K^T of an update with any gain K, from
// U = P H^T and S = H P H^T + R, expanded: P - K U^T - U K^T + K S K^T = P + V K^T + K V^T with
// V = K S / 2 - U. The same matrix without forming I - K H (6x6 products) and exactly symmetric.
template <int M>
void joseph_update(Mat6& P, const Eigen::Matrix<double, 6, M>& K,
                   const Eigen::Matrix<double, 6, M>& U, const Eigen::Matrix<double, M, M>& S) {
  const Eigen::Matrix<double, 6, M> V = 0.5 * (K * S) - U;
  const Mat6 D = V * K.transpose();
  P += D + D.transpose();
}
}  // namespace

Mekf::Mekf(const MekfParams& params)
    : p_(params), rest_(rest_config(params.rest)), gate_(params.mag) {
  reset();
}

void Mekf::reset() {
  const MagGateState keep = gate_.state();
  s_ = MekfState{};
  rest_.reset();
  gate_.restore(keep);
  gate_.reset_learnt();
  s_.P.setZero();
  s_.P.topLeftCorner<3, 3>().diagonal() << p_.init_tilt_sigma_rad * p_.init_tilt_sigma_rad,
      p_.init_tilt_sigma_rad * p_.init_tilt_sigma_rad, M_PI * M_PI;
  s_.P.bottomRightCorner<3, 3>() =
      Mat3::Identity() * p_.init_bias_sigma_rad_s * p_.init_bias_sigma_rad_s;
}

void Mekf::reset_to(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias_rad_s) {
  reset();
  s_.q_nb = q_nb.normalized();
  s_.gyro_bias_rad_s = gyro_bias_rad_s;
  s_.P(2, 2) = p_.init_heading_sigma_rad * p_.init_heading_sigma_rad;
  s_.health.initialising = false;
  s_.health.heading_initialised = true;
}

void Mekf::set_state(const MekfState& s) {
  s_ = s;
  // Every update keeps P exactly symmetric (its block and Joseph forms add a matrix and its
  // transpose), and some read only one triangle: a state from outside is made so once, here.
  s_.P = 0.5 * (s.P + s.P.transpose());
  rest_.restore(s.rest);
  gate_.restore(s.mag_gate);
}

void Mekf::align_tilt(const Eigen::Vector3d& accel_m_s2) {
  s_.q_nb = align_from_accel(accel_m_s2);
  s_.health.initialising = false;
}

void Mekf::update_imu(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2,
                      double dt_s) {
  if (!gyro_rad_s.allFinite() || !accel_m_s2.allFinite() || !(dt_s > 0.0)) return;
  if (s_.health.initialising) {
    if (accel_m_s2.norm() > 1e-3) align_tilt(accel_m_s2);
    s_.rate_rad_s = gyro_rad_s - s_.gyro_bias_rad_s;
    return;
  }
  s_.health.at_rest = rest_.update(gyro_rad_s, accel_m_s2, dt_s, s_.gyro_bias_rad_s);
  s_.rest = rest_.state();
  update_gyro(gyro_rad_s, dt_s);
  update_accel(accel_m_s2, dt_s);
  if (s_.health.at_rest) {
    // At rest the low-passed gyro reads the bias: observe it (H = [0 I]).
    const double r = p_.rest_bias_noise_rad_s * p_.rest_bias_noise_rad_s;
    const Eigen::Matrix<double, 6, 3> U = s_.P.rightCols<3>();
    const Mat3 S = s_.P.bottomRightCorner<3, 3>() + Mat3::Identity() * r;
    const Eigen::Matrix<double, 6, 3> K = U * S.inverse();
    const Eigen::Vector3d nu = rest_.gyro_mean_rad_s() - s_.gyro_bias_rad_s;
    apply_correction(K * nu);
    joseph_update<3>(s_.P, K, U, S);
  }
  guard();
}

void Mekf::update_gyro(const Eigen::Vector3d& gyro_rad_s, double dt_s) {
  if (!gyro_rad_s.allFinite() || !(dt_s > 0.0) || s_.health.initialising) return;
  s_.rate_rad_s = gyro_rad_s - s_.gyro_bias_rad_s;
  s_.q_nb = (s_.q_nb * navmath::quat_exp(s_.rate_rad_s * dt_s)).normalized();
  // Error dynamics (world-frame attitude error): dtheta' = -R_nb db.
  // P <- Phi P Phi^T with Phi = [I G; 0 I], G = -R_nb dt, by blocks (A = P_aa, B = P_ab,
  // C = P_bb): A + G B^T + B G^T + G C G^T, B + G C, C (54 products instead of 432). The
  // attitude block as A + Z + Z^T with Z = G (B + G C / 2)^T stays exactly symmetric.
  const Mat3 G = s_.q_nb.toRotationMatrix() * -dt_s;
  const Mat3 GC = G * s_.P.bottomRightCorner<3, 3>();
  const Mat3 B_new = s_.P.topRightCorner<3, 3>() + GC;
  const Mat3 Z = G * (B_new - 0.5 * GC).transpose();
  s_.P.topLeftCorner<3, 3>() += Z + Z.transpose();
  s_.P.topRightCorner<3, 3>() = B_new;
  s_.P.bottomLeftCorner<3, 3>() = B_new.transpose();
  s_.P.topLeftCorner<3, 3>().diagonal().array() +=
      p_.gyro_noise_rad_s_rthz * p_.gyro_noise_rad_s_rthz * dt_s;
  if (p_.gyro_scale_sigma > 0.0) {
    // Scale-factor error about each body axis, turned into NED: R diag(s^2 |dtheta_i|) R^T.
    const Mat3 r = s_.q_nb.toRotationMatrix();
    const Eigen::Vector3d turned_rad = (s_.rate_rad_s * dt_s).cwiseAbs();
    s_.P.topLeftCorner<3, 3>() +=
        (p_.gyro_scale_sigma * p_.gyro_scale_sigma) * (r * turned_rad.asDiagonal() * r.transpose());
  }
  s_.P.bottomRightCorner<3, 3>().diagonal().array() +=
      p_.bias_walk_rad_s2_rthz * p_.bias_walk_rad_s2_rthz * dt_s;
}

void Mekf::update_accel(const Eigen::Vector3d& accel_m_s2, double dt_s) {
  auto& h = s_.health;
  const double f_norm = accel_m_s2.norm();
  if (!accel_m_s2.allFinite() || !(f_norm > 1e-3) || h.initialising) return;
  s_.last_accel_m_s2 = accel_m_s2;
  // The specific force seen in NED through the current estimate, low-passed: while the body
  // accelerates back and forth its mean is still gravity (the estimate's corrections rotate
  // this filter's state along, see apply_correction).
  const Eigen::Vector3d f_n = s_.q_nb * accel_m_s2;
  if (!s_.accel_lp_primed || p_.accel_lpf_tau_s <= 0.0) {
    s_.accel_lp_ned_m_s2 = f_n;
    s_.accel_lp_primed = true;
  } else {
    s_.accel_lp_ned_m_s2 += std::clamp(dt_s / p_.accel_lpf_tau_s, 0.0, 1.0) * (f_n - s_.accel_lp_ned_m_s2);
  }
  const Eigen::Vector3d& a_lp = s_.accel_lp_ned_m_s2;
  const double lp_norm = a_lp.norm();
  const double dyn = std::abs(lp_norm - p_.gravity_m_s2);
  h.accel_down_weighted = false;
  if (dyn > p_.accel_reject_m_s2 || !(lp_norm > 1e-3)) {
    h.accel_rejected = true;
    h.accel_test_ratio = dyn / p_.accel_reject_m_s2;
    return;
  }
  // Only the direction carries attitude: scaled to |g| the innovation has no radial part, and
  // the departure from g counts as extra (dynamic) noise.
  // f_n(estimated) = exp(-dtheta) f_n(true) ~ a_ref + [a_ref]x dtheta.
  // With a_ref = (0, 0, -g), H = [[a_ref]x 0] has the rows (0 g 0 | 0), (-g 0 0 | 0) and zero:
  // the down component of the innovation carries no attitude (S is block-diagonal, [S2 0; 0 r]),
  // it counts in the chi-square test only. The update is the 2-row one (H2, S2) below.
  const double g = p_.gravity_m_s2;
  const Eigen::Vector3d nu = a_lp * (g / lp_norm) - Eigen::Vector3d(0.0, 0.0, -g);
  const double sigma = p_.accel_noise_m_s2 + p_.accel_dyn_gain * dyn;
  h.accel_down_weighted = sigma > 1.5 * p_.accel_noise_m_s2;
  const double r = sigma * sigma;
  Eigen::Matrix<double, 6, 2> U;  // P H2^T
  U.col(0) = g * s_.P.col(1);
  U.col(1) = -g * s_.P.col(0);
  Eigen::Matrix2d S;
  S << g * U(1, 0) + r, g * U(1, 1), g * U(1, 1), -g * U(0, 1) + r;
  const Eigen::Matrix2d S_inv = S.inverse();
  const Eigen::Vector2d nu2 = nu.head<2>();
  const double d2 = nu2.dot(S_inv * nu2) + nu.z() * nu.z() / r;
  h.accel_test_ratio = d2 / p_.accel_gate_chi2;
  if (h.accel_test_ratio > 1.0) {
    h.accel_rejected = true;
    return;
  }
  h.accel_rejected = false;
  const Eigen::Matrix<double, 6, 2> K = U * S_inv;
  apply_correction(K * nu2);
  joseph_update<2>(s_.P, K, U, S);
}

void Mekf::update_mag(const Eigen::Vector3d& mag_uT, double dt_s) {
  auto& h = s_.health;
  if (!mag_uT.allFinite() || !(mag_uT.norm() > 1e-6) || !(dt_s > 0.0) || h.initialising) return;
  const Eigen::Vector3d m_n = s_.q_nb * mag_uT;
  const double heading = field_heading_ned_rad(m_n);
  if (!std::isfinite(heading)) {
    h.mag_rejected = true;
    return;
  }
  if (!h.heading_initialised) {
    // Static alignment of heading: the first field sample, with the variance that says so.
    s_.q_nb = rotate_about_down(s_.q_nb, p_.declination_rad - heading);
    s_.P.row(2).setZero();
    s_.P.col(2).setZero();
    s_.P(2, 2) = p_.init_heading_sigma_rad * p_.init_heading_sigma_rad;
    h.heading_initialised = true;
    gate_.accept(s_.q_nb * mag_uT, dt_s);
    s_.mag_gate = gate_.state();
    return;
  }
  const bool ok = gate_.accept(m_n, dt_s);
  s_.mag_gate = gate_.state();
  h.mag_disturbed = !ok;
  if (!ok) {
    h.mag_rejected = true;
    return;
  }
  // Scalar heading innovation; H = e_z on the attitude error.
  const double nu = navmath::wrap_pi(p_.declination_rad - heading);
  const double r = p_.heading_noise_rad * p_.heading_noise_rad;
  const double S = s_.P(2, 2) + r;
  h.mag_test_ratio = nu * nu / S / p_.mag_gate_chi2;
  if (h.mag_test_ratio > 1.0) {
    h.mag_rejected = true;
    return;
  }
  h.mag_rejected = false;
  const Vec6 U = s_.P.col(2);
  Vec6 K = U / S;
  // Heading only: no tilt correction, and the bias learns only about the body's vertical.
  K(0) = 0.0;
  K(1) = 0.0;
  const Eigen::Vector3d up_b = s_.q_nb.conjugate() * Eigen::Vector3d::UnitZ();
  K.tail<3>() = up_b * up_b.dot(K.tail<3>());
  apply_correction(K * nu);
  // Not the optimal gain any more: the Joseph form keeps P right for the gain applied.
  joseph_update<1>(s_.P, K, U, Eigen::Matrix<double, 1, 1>(S));
  guard();
}

void Mekf::apply_correction(const Vec6& dx) {
  const Eigen::Quaterniond dq = navmath::quat_exp(dx.head<3>());
  s_.q_nb = (dq * s_.q_nb).normalized();
  s_.gyro_bias_rad_s += dx.tail<3>();
  // The low-passed specific force was rotated into NED with the old estimate.
  s_.accel_lp_ned_m_s2 = dq * s_.accel_lp_ned_m_s2;
}

void Mekf::guard() {
  auto& h = s_.health;
  h.covariance_bound = false;
  for (int i = 0; i < 6; ++i) {
    const double max_var = i < 3 ? p_.max_att_var_rad2 : p_.max_bias_var;
    if (s_.P(i, i) > max_var) {
      const double k = std::sqrt(max_var / s_.P(i, i));
      s_.P.row(i) *= k;
      s_.P.col(i) *= k;
      h.covariance_bound = true;
    }
  }
  if (!s_.q_nb.coeffs().allFinite() || !s_.gyro_bias_rad_s.allFinite() || !s_.P.allFinite() ||
      (s_.P.diagonal().array() < 0.0).any()) {
    // Start again from the last accelerometer sample rather than propagate garbage.
    const Eigen::Vector3d accel = s_.last_accel_m_s2;
    reset();
    if (accel.allFinite() && accel.norm() > 1e-3) align_tilt(accel);
    s_.health.numerical_fault = true;
  }
}

}  // namespace insd::attitude
