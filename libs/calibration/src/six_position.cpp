#include "insd/calibration/six_position.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit_common.hpp"

namespace insd::calibration {

std::string face_name(Face f) {
  static const char* names[kFaces] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return names[static_cast<int>(f)];
}

std::string face_guidance(Face f) {
  return "place the board with " + face_name(f) + " up (pointing at the sky), keep it still for 3 s";
}

std::optional<Face> face_of(const Eigen::Vector3d& a) {
  const double n = a.norm();
  if (!(n > 0.0)) return std::nullopt;
  Eigen::Index axis = 0;
  a.cwiseAbs().maxCoeff(&axis);
  if (std::abs(a[axis]) < 0.9 * n) return std::nullopt;
  return static_cast<Face>(2 * axis + (a[axis] > 0.0 ? 0 : 1));
}

std::array<bool, kFaces> faces_seen(std::span<const StaticSegment> segments) {
  std::array<bool, kFaces> seen{};
  for (const auto& s : segments)
    if (auto f = face_of(s.stats.accel_mean_m_s2)) seen[static_cast<std::size_t>(*f)] = true;
  return seen;
}

Outcome<SixPosition> calibrate_six_position(std::span<const StaticSegment> segments, double gravity_m_s2) {
  using detail::fmt;
  // Every still segment of a face counts, weighted by its samples.
  std::array<Eigen::Vector3d, kFaces> sum{};
  std::array<double, kFaces> n{};
  for (auto& s : sum) s.setZero();
  for (const auto& seg : segments) {
    const auto f = face_of(seg.stats.accel_mean_m_s2);
    if (!f) continue;
    const auto k = static_cast<std::size_t>(*f);
    sum[k] += seg.stats.accel_mean_m_s2 * static_cast<double>(seg.stats.n);
    n[k] += static_cast<double>(seg.stats.n);
  }
  std::string missing;
  for (int f = 0; f < kFaces; ++f)
    if (n[static_cast<std::size_t>(f)] == 0.0) missing += (missing.empty() ? "" : ", ") + face_name(static_cast<Face>(f));
  if (!missing.empty()) {
    return Outcome<SixPosition>::refuse("no still position found with " + missing +
                                        " up; hold the board still (>= 2 s) with each axis up and down in turn");
  }
  SixPosition out;
  for (int f = 0; f < kFaces; ++f) out.mean_m_s2[static_cast<std::size_t>(f)] = sum[static_cast<std::size_t>(f)] / n[static_cast<std::size_t>(f)];
  for (int axis = 0; axis < 3; ++axis) {
    const double up = out.mean_m_s2[static_cast<std::size_t>(2 * axis)][axis];
    const double down = out.mean_m_s2[static_cast<std::size_t>(2 * axis + 1)][axis];
    if (!(up - down > 0.5 * gravity_m_s2)) {
      return Outcome<SixPosition>::refuse("axis " + face_name(static_cast<Face>(2 * axis)).substr(1) +
                                          ": up and down readings differ by only " + fmt(up - down) +
                                          " m/s^2; is that axis working?");
    }
    out.offset_m_s2[axis] = 0.5 * (up + down);
    out.scale[axis] = 2.0 * gravity_m_s2 / (up - down);
  }
  double ss = 0.0;
  for (int f = 0; f < kFaces; ++f) {
    const auto k = static_cast<std::size_t>(f);
    const Eigen::Vector3d cal = out.scale.cwiseProduct(out.mean_m_s2[k] - out.offset_m_s2);
    Eigen::Vector3d ideal = Eigen::Vector3d::Zero();
    ideal[f / 2] = (f % 2 == 0) ? 1.0 : -1.0;
    out.tilt_deg[k] = std::acos(std::clamp(cal.normalized().dot(ideal), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    ss += std::pow(cal.norm() - gravity_m_s2, 2);
  }
  out.norm_rms_error_m_s2 = std::sqrt(ss / kFaces);
  return Outcome<SixPosition>::ok(out);
}

}  // namespace insd::calibration
