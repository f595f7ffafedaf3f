// Shape and coverage of a cloud of magnetometer readings: what decides whether the data can
// determine a model at all, before any fit is tried.
//
// - principal spreads: standard deviations along the cloud's principal axes; the smallest over
//   the largest says how far the data are from a plane (rotation about one axis only draws a
//   circle, which leaves a 3-D ellipsoid undetermined).
// - sphere coverage: the fraction of 100 near-equal-area cells (a Fibonacci lattice) that the
//   directions from the centre hit; shown while recording so a person knows where to turn next.
// - circle coverage: the fraction of 36 ten-degree sectors of the XY plane hit (2-D model).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace insd::calibration {

using Points = std::vector<Eigen::Vector3d>;

struct CloudShape {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d principal_std = Eigen::Vector3d::Zero();  // ascending
  Eigen::Vector3d thinnest_axis = Eigen::Vector3d::UnitZ();  // normal of the best plane
  double rms_radius = 0.0;  // RMS distance from the centroid

  // Smallest over largest principal spread: 0 for a plane, ~1 for a full sphere.
  double flatness_ratio() const {
    return principal_std[2] > 0.0 ? principal_std[0] / principal_std[2] : 0.0;
  }
};

CloudShape cloud_shape(const Points& points);

inline constexpr int kSphereCells = 100;
inline constexpr int kCircleSectors = 36;

// Fraction (0..1) of the sphere's cells hit by the directions of (p - centre).
double sphere_coverage(const Points& points, const Eigen::Vector3d& centre);
// Fraction (0..1) of the XY circle's 10-degree sectors hit by (p - centre) projected on XY.
double circle_coverage(const Points& points, const Eigen::Vector3d& centre);

// Relative spread of the norms: std(|p|) / mean(|p|) over all points, over XYZ or XY only.
double norm_relative_spread(const Points& points, bool xy_only = false);

}  // namespace insd::calibration
