#include "insd/calibration/point_cloud.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace insd::calibration {

CloudShape cloud_shape(const Points& points) {
  CloudShape s;
  if (points.empty()) return s;
  const double n = static_cast<double>(points.size());
  for (const auto& p : points) s.centroid += p;
  s.centroid /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - s.centroid;
    cov += d * d.transpose();
  }
  cov /= n;
  s.rms_radius = std::sqrt(std::max(cov.trace(), 0.0));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  s.principal_std = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  s.thinnest_axis = eig.eigenvectors().col(0);
  return s;
}

namespace {

// Cell centres of a Fibonacci lattice: near-equal areas without a polar pile-up.
const std::array<Eigen::Vector3d, kSphereCells>& sphere_cells() {
  static const std::array<Eigen::Vector3d, kSphereCells> cells = [] {
    std::array<Eigen::Vector3d, kSphereCells> c;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kSphereCells; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / kSphereCells;
      const double r = std::sqrt(1.0 - z * z);
      const double phi = golden * i;
      c[static_cast<std::size_t>(i)] = {r * std::cos(phi), r * std::sin(phi), z};
    }
    return c;
  }();
  return cells;
}

}  // namespace

double sphere_coverage(const Points& points, const Eigen::Vector3d& centre) {
  const auto& cells = sphere_cells();
  std::array<bool, kSphereCells> hit{};
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - centre;
    const double norm = d.norm();
    if (!(norm > 0.0)) continue;
    int best = 0;
    double best_dot = -2.0;
    for (int i = 0; i < kSphereCells; ++i) {
      const double dot = cells[static_cast<std::size_t>(i)].dot(d) / norm;
      if (dot > best_dot) best_dot = dot, best = i;
    }
    hit[static_cast<std::size_t>(best)] = true;
  }
  int n = 0;
  for (bool h : hit) n += h ? 1 : 0;
  return static_cast<double>(n) / kSphereCells;
}

double circle_coverage(const Points& points, const Eigen::Vector3d& centre) {
  std::array<bool, kCircleSectors> hit{};
  for (const auto& p : points) {
    const double dx = p.x() - centre.x(), dy = p.y() - centre.y();
    if (dx == 0.0 && dy == 0.0) continue;
    const double a = std::atan2(dy, dx) + std::numbers::pi;  // 0..2pi
    auto k = static_cast<int>(a / (2.0 * std::numbers::pi) * kCircleSectors);
    if (k >= kCircleSectors) k = kCircleSectors - 1;
    hit[static_cast<std::size_t>(k)] = true;
  }
  int n = 0;
  for (bool h : hit) n += h ? 1 : 0;
  return static_cast<double>(n) / kCircleSectors;
}

double norm_relative_spread(const Points& points, bool xy_only) {
  if (points.size() < 2) return 0.0;
  double sum = 0.0, sum2 = 0.0;
  for (const auto& p : points) {
    const double r = xy_only ? p.head<2>().norm() : p.norm();
    sum += r;
    sum2 += r * r;
  }
  const double n = static_cast<double>(points.size());
  const double mean = sum / n;
  const double var = std::max(sum2 / n - mean * mean, 0.0);
  return mean > 0.0 ? std::sqrt(var) / mean : 0.0;
}

}  // namespace insd::calibration
