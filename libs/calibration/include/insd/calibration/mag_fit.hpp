// Magnetometer model fits: the seed's 2-D ellipse (section 2.1 (4), eq. 10) and a full 3-D
// ellipsoid (hard iron + symmetric soft iron).
//
// Both fits work the same way: an algebraic least-squares fit (linear in the conic's
// coefficients, solved by SVD so a rank-deficient design is seen, not hidden) gives a start,
// then Levenberg-Marquardt (Eigen's) minimises the radial residual in calibrated space,
// |S (m - o)| - R, which, unlike the algebraic residual, is in uT and does not favour the
// flat side of the ellipsoid. The data are centred and scaled before fitting so the design is
// well conditioned whatever the offset.
//
// 2-D (eq. 10): (x - l)^2 / a^2 + (y - k)^2 / b^2 = 1, no rotation (the seed found it
// negligible): offset (l, k, 0), soft iron diag(R/a, R/b, 1). Z is left raw: rotation in the
// plane cannot observe it.
// 3-D: (m - o)^T A (m - o) = 1, A symmetric positive definite; soft iron S = R * A^(1/2)
// (symmetric: the remaining rotation is unobservable from the field norm alone and is left to
// the mounting).
// R: `radius_uT` when > 0 (the local field, or its horizontal part for 2-D), else the fitted
// geometric-mean radius, so calibrated values stay in uT.
#pragma once

#include "insd/calibration/mag_calibration.hpp"
#include "insd/calibration/outcome.hpp"
#include "insd/calibration/point_cloud.hpp"

namespace insd::calibration {

struct MagFit {
  MagModel model = MagModel::k3d;
  MagCalibration cal;
  double radius_uT = 0.0;         // what calibrated norms are mapped to
  double fitted_radius_uT = 0.0;  // geometric-mean radius of the fitted ellipse(oid), raw units
  Eigen::Vector3d semi_axes_uT = Eigen::Vector3d::Zero();  // of the fitted shape (2-D: z = 0)
  double design_conditioning = 0.0;  // smallest / largest singular value of the algebraic design
  int lm_iterations = 0;
};

inline constexpr std::size_t kMinPoints2d = 20;
inline constexpr std::size_t kMinPoints3d = 50;
// The thinnest principal spread must be at least this fraction of the widest for 3-D.
inline constexpr double kMinFlatnessRatio3d = 0.2;
inline constexpr double kMinSphereCoverage3d = 0.2;
inline constexpr double kMinCircleCoverage2d = 0.5;

Outcome<MagFit> fit_ellipse_2d(const Points& raw_uT, double radius_uT = 0.0);
Outcome<MagFit> fit_ellipsoid_3d(const Points& raw_uT, double radius_uT = 0.0);

// |calibrated| - radius for each point (2-D: the XY norm only).
std::vector<double> radial_residuals_uT(const MagFit& fit, const Points& raw_uT);

}  // namespace insd::calibration
