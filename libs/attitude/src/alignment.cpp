#include "insd/attitude/alignment.hpp"

#include <cmath>

#include "insd/navmath/angles.hpp"

namespace insd::attitude {

namespace {

// R_nb from the NED axes expressed in body coordinates (the rows of R_nb).
Eigen::Quaterniond from_axes(const Eigen::Vector3d& north_b, const Eigen::Vector3d& east_b,
                             const Eigen::Vector3d& down_b) {
  Eigen::Matrix3d r_nb;
  r_nb.row(0) = north_b.transpose();
  r_nb.row(1) = east_b.transpose();
  r_nb.row(2) = down_b.transpose();
  return Eigen::Quaterniond(r_nb).normalized();
}

}  // namespace

Eigen::Quaterniond align_from_accel(const Eigen::Vector3d& accel_m_s2) {
  // At rest the specific force points up, so down is its opposite.
  const Eigen::Vector3d down_b = -accel_m_s2.normalized();
  // Pick the body axis least aligned with down as the heading reference.
  Eigen::Vector3d ref = Eigen::Vector3d::UnitX();
  if (std::abs(down_b.x()) > 0.9) ref = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d east_b = down_b.cross(ref).normalized();
  const Eigen::Vector3d north_b = east_b.cross(down_b);
  return from_axes(north_b, east_b, down_b);
}

Eigen::Quaterniond align_from_accel_mag(const Eigen::Vector3d& accel_m_s2,
                                        const Eigen::Vector3d& mag_uT, double declination_rad) {
  const Eigen::Vector3d down_b = -accel_m_s2.normalized();
  const Eigen::Vector3d east_dir = down_b.cross(mag_uT);
  if (east_dir.norm() < 1e-3 * mag_uT.norm() || !std::isfinite(east_dir.norm()))
    return align_from_accel(accel_m_s2);
  const Eigen::Vector3d east_b = east_dir.normalized();
  const Eigen::Vector3d north_b = east_b.cross(down_b);
  // Magnetic north frame first, then turned to true north.
  return rotate_about_down(from_axes(north_b, east_b, down_b), declination_rad);
}

double field_heading_rad(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& mag_uT) {
  return field_heading_ned_rad(q_nb * mag_uT);
}

double field_heading_ned_rad(const Eigen::Vector3d& m_n) {
  const double horizontal = std::hypot(m_n.x(), m_n.y());
  if (!(horizontal > 1e-6 * (m_n.norm() + 1e-12))) return std::nan("");
  return std::atan2(m_n.y(), m_n.x());
}

Eigen::Quaterniond rotate_about_down(const Eigen::Quaterniond& q_nb, double angle_rad) {
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ())) * q_nb)
      .normalized();
}

}  // namespace insd::attitude
