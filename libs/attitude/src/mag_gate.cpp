#include "insd/attitude/mag_gate.hpp"

#include <algorithm>
#include <cmath>

namespace insd::attitude {

namespace {
double dip_of(const Eigen::Vector3d& m_n) { return std::atan2(m_n.z(), std::hypot(m_n.x(), m_n.y())); }
}  // namespace

void MagGate::set_site_field(const Eigen::Vector3d& field_ned_uT) {
  if (!field_ned_uT.allFinite() || field_ned_uT.norm() < 1e-3) return;
  s_.ref_norm_uT = field_ned_uT.norm();
  s_.ref_dip_rad = dip_of(field_ned_uT);
  s_.valid = true;
  s_.fixed = true;
}

void MagGate::reset_learnt() {
  if (!s_.fixed) s_.valid = false;
  s_.disturbed_s = 0.0;
  s_.disturbed = false;
}

bool MagGate::accept(const Eigen::Vector3d& m_n, double dt_s) {
  const double norm = m_n.norm();
  const double dip = dip_of(m_n);
  if (!s_.valid) {
    s_.ref_norm_uT = norm;
    s_.ref_dip_rad = dip;
    s_.valid = true;
    s_.disturbed = false;
    s_.norm_ratio = 1.0;
    return true;
  }
  s_.norm_ratio = norm / s_.ref_norm_uT;
  s_.disturbed = std::abs(s_.norm_ratio - 1.0) > p_.norm_tol ||
                 std::abs(dip - s_.ref_dip_rad) > p_.dip_tol_rad;
  if (s_.disturbed) {
    s_.disturbed_s += dt_s;
    if (!s_.fixed && s_.disturbed_s > p_.reject_max_s) {
      s_.ref_norm_uT = norm;
      s_.ref_dip_rad = dip;
      s_.disturbed_s = 0.0;
    }
    return false;
  }
  s_.disturbed_s = 0.0;
  if (!s_.fixed) {
    const double k = std::clamp(dt_s / p_.ref_tau_s, 0.0, 1.0);
    s_.ref_norm_uT += k * (norm - s_.ref_norm_uT);
    s_.ref_dip_rad += k * (dip - s_.ref_dip_rad);
  }
  return true;
}

}  // namespace insd::attitude
