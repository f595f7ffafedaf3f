// The 3-D ellipsoid: hard-iron offset and symmetric soft-iron matrix.
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "fit_common.hpp"
#include "insd/calibration/mag_fit.hpp"

namespace insd::calibration {
namespace {

Eigen::Matrix3d symmetric_of(const Eigen::VectorXd& x) {
  Eigen::Matrix3d l;
  l << x[3], x[6], x[7],
       x[6], x[4], x[8],
       x[7], x[8], x[5];
  return l;
}

// Parameters x = (c, L00, L11, L22, L01, L02, L12) in normalised units; residual |L (p - c)| - 1:
// the radial distance in calibrated space from the unit sphere.
struct EllipsoidResidual : Eigen::DenseFunctor<double> {
  const Points& pts;
  explicit EllipsoidResidual(const Points& p) : DenseFunctor(9, static_cast<int>(p.size())), pts(p) {}

  int operator()(const InputType& x, ValueType& f) const {
    const Eigen::Matrix3d l = symmetric_of(x);
    const Eigen::Vector3d c = x.head<3>();
    for (std::size_t i = 0; i < pts.size(); ++i)
      f[static_cast<Eigen::Index>(i)] = (l * (pts[i] - c)).norm() - 1.0;
    return 0;
  }
  int df(const InputType& x, JacobianType& j) const {
    const Eigen::Matrix3d l = symmetric_of(x);
    const Eigen::Vector3d c = x.head<3>();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d d = pts[i] - c;
      const Eigen::Vector3d u = l * d;
      const double r = std::max(u.norm(), 1e-12);
      const Eigen::Vector3d dc = -(l * u) / r;
      const auto row = static_cast<Eigen::Index>(i);
      j(row, 0) = dc.x();
      j(row, 1) = dc.y();
      j(row, 2) = dc.z();
      j(row, 3) = u.x() * d.x() / r;
      j(row, 4) = u.y() * d.y() / r;
      j(row, 5) = u.z() * d.z() / r;
      j(row, 6) = (u.x() * d.y() + u.y() * d.x()) / r;
      j(row, 7) = (u.x() * d.z() + u.z() * d.x()) / r;
      j(row, 8) = (u.y() * d.z() + u.z() * d.y()) / r;
    }
    return 0;
  }
};

}  // namespace

Outcome<MagFit> fit_ellipsoid_3d(const Points& raw_uT, double radius_uT) {
  using detail::fmt;
  if (raw_uT.size() < kMinPoints3d) {
    return Outcome<MagFit>::refuse("only " + std::to_string(raw_uT.size()) +
                                   " magnetometer points; the 3-D model needs at least " +
                                   std::to_string(kMinPoints3d) + " spread over many orientations");
  }
  const CloudShape shape = cloud_shape(raw_uT);
  if (!(shape.rms_radius > detail::kMinRmsRadius_uT)) {
    return Outcome<MagFit>::refuse("the readings are all (nearly) identical (spread " +
                                   fmt(shape.rms_radius, 3) +
                                   " uT): the device did not rotate; turn it through every direction");
  }
  if (shape.flatness_ratio() < kMinFlatnessRatio3d) {
    const Eigen::Vector3d& n = shape.thinnest_axis;
    return Outcome<MagFit>::refuse(
        "the readings lie close to a plane (thinnest spread " + fmt(100.0 * shape.flatness_ratio(), 0) +
        " % of the widest, need " + fmt(100.0 * kMinFlatnessRatio3d, 0) +
        " %; plane normal [" + fmt(n.x()) + ", " + fmt(n.y()) + ", " + fmt(n.z()) +
        "]): rotation about one axis only cannot determine the 3-D model; tilt the device through "
        "other axes too, or use --model 2d for a vehicle that only turns in the plane");
  }
  const double coverage = sphere_coverage(raw_uT, shape.centroid);
  if (coverage < kMinSphereCoverage3d) {
    return Outcome<MagFit>::refuse("the readings cover only " + fmt(100.0 * coverage, 0) +
                                   " % of the sphere of directions (need " +
                                   fmt(100.0 * kMinSphereCoverage3d, 0) +
                                   " %): rotate the device through more orientations");
  }

  const double scale = shape.rms_radius;
  Points pts;
  pts.reserve(raw_uT.size());
  for (const auto& p : raw_uT) pts.push_back((p - shape.centroid) / scale);

  // x^T M x + 2 v^T x = 1 with M symmetric: 9 unknowns, right-hand side 1 (the centroid is inside
  // the ellipsoid, so the constant term cannot vanish).
  Eigen::MatrixXd design(pts.size(), 9);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d& p = pts[i];
    design.row(static_cast<Eigen::Index>(i)) << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(),
        2 * p.x() * p.y(), 2 * p.x() * p.z(), 2 * p.y() * p.z(), 2 * p.x(), 2 * p.y(), 2 * p.z();
  }
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(design.rows());
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double conditioning = sv[sv.size() - 1] / sv[0];
  if (!(conditioning > 1e-6)) {
    return Outcome<MagFit>::refuse("the readings do not determine the 9 ellipsoid parameters "
                                   "(design conditioning " + fmt(conditioning, 8) +
                                   "): rotate the device through more orientations");
  }
  const Eigen::VectorXd q = svd.solve(ones);
  Eigen::Matrix3d m;
  m << q[0], q[3], q[4], q[3], q[1], q[5], q[4], q[5], q[2];
  const Eigen::Vector3d v(q[6], q[7], q[8]);
  const Eigen::Vector3d c0 = -m.ldlt().solve(v);
  const double g = 1.0 + c0.dot(m * c0);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m / g);
  if (!(g > 0.0) || !(eig.eigenvalues().minCoeff() > 0.0)) {
    return Outcome<MagFit>::refuse("the readings are not on an ellipsoid (the algebraic fit is "
                                   "not positive definite): check for magnetic disturbances and "
                                   "rotate through more orientations");
  }
  const Eigen::Matrix3d l0 = eig.operatorSqrt();
  Eigen::VectorXd x(9);
  x << c0, l0(0, 0), l0(1, 1), l0(2, 2), l0(0, 1), l0(0, 2), l0(1, 2);

  EllipsoidResidual functor(pts);
  Eigen::LevenbergMarquardt<EllipsoidResidual> lm(functor);
  lm.setMaxfev(400);
  Eigen::VectorXd refined = x;
  lm.minimize(refined);
  Eigen::Matrix3d l = symmetric_of(refined);
  eig.compute(l);
  if (refined.allFinite() && eig.eigenvalues().minCoeff() > 0.0) {
    x = refined;
  } else {
    l = l0;  // keep the algebraic solution: the refinement left the positive-definite cone
  }

  MagFit fit;
  fit.model = MagModel::k3d;
  fit.design_conditioning = conditioning;
  fit.lm_iterations = static_cast<int>(lm.iterations());
  const Eigen::Matrix3d w_unit = l / scale;  // raw uT -> unit sphere
  eig.compute(w_unit);
  fit.semi_axes_uT = eig.eigenvalues().cwiseInverse();
  fit.fitted_radius_uT = std::cbrt(fit.semi_axes_uT.prod());
  fit.radius_uT = radius_uT > 0.0 ? radius_uT : fit.fitted_radius_uT;
  fit.cal.offset_uT = shape.centroid + scale * x.head<3>();
  fit.cal.soft_iron = fit.radius_uT * w_unit;
  return Outcome<MagFit>::ok(fit);
}

}  // namespace insd::calibration
