// The seed's XY ellipse, eq. (10), fitted algebraically then refined by Levenberg-Marquardt.
#include <cmath>

#include <Eigen/SVD>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "fit_common.hpp"
#include "insd/calibration/mag_fit.hpp"

namespace insd::calibration {
namespace {

// Parameters x = (l, k, 1/a, 1/b) in normalised units; residual sqrt(u^2 + v^2) - 1 with
// u = (x - l)/a, v = (y - k)/b.
struct EllipseResidual : Eigen::DenseFunctor<double> {
  const std::vector<Eigen::Vector2d>& pts;
  explicit EllipseResidual(const std::vector<Eigen::Vector2d>& p)
      : DenseFunctor(4, static_cast<int>(p.size())), pts(p) {}

  int operator()(const InputType& x, ValueType& f) const {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double u = (pts[i].x() - x[0]) * x[2], v = (pts[i].y() - x[1]) * x[3];
      f[static_cast<Eigen::Index>(i)] = std::hypot(u, v) - 1.0;
    }
    return 0;
  }
  int df(const InputType& x, JacobianType& j) const {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double dx = pts[i].x() - x[0], dy = pts[i].y() - x[1];
      const double u = dx * x[2], v = dy * x[3];
      const double r = std::max(std::hypot(u, v), 1e-12);
      const auto row = static_cast<Eigen::Index>(i);
      j(row, 0) = -u * x[2] / r;
      j(row, 1) = -v * x[3] / r;
      j(row, 2) = u * dx / r;
      j(row, 3) = v * dy / r;
    }
    return 0;
  }
};

}  // namespace

Outcome<MagFit> fit_ellipse_2d(const Points& raw_uT, double radius_uT) {
  using detail::fmt;
  if (raw_uT.size() < kMinPoints2d) {
    return Outcome<MagFit>::refuse("only " + std::to_string(raw_uT.size()) +
                                   " magnetometer points; the 2-D model needs at least " +
                                   std::to_string(kMinPoints2d) + " over a full turn");
  }
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& p : raw_uT) centre += p.head<2>();
  centre /= static_cast<double>(raw_uT.size());
  double ms = 0.0;
  for (const auto& p : raw_uT) ms += (p.head<2>() - centre).squaredNorm();
  const double rms = std::sqrt(ms / static_cast<double>(raw_uT.size()));
  if (!(rms > detail::kMinRmsRadius_uT)) {
    return Outcome<MagFit>::refuse("the XY readings are all (nearly) identical (spread " +
                                   fmt(rms, 3) + " uT): turn the vehicle through a full circle");
  }
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(raw_uT.size());
  for (const auto& p : raw_uT) pts.emplace_back((p.head<2>() - centre) / rms);

  // eq. (10) expanded: A x^2 + B y^2 + C x + D y = 1 (valid while the origin, here the centroid,
  // is inside the ellipse, which it is for any arc of a convex curve).
  Eigen::MatrixXd design(pts.size(), 4);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double x = pts[i].x(), y = pts[i].y();
    design.row(static_cast<Eigen::Index>(i)) << x * x, y * y, x, y;
  }
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(design.rows());
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double conditioning = sv[sv.size() - 1] / sv[0];
  if (!(conditioning > 1e-6)) {
    return Outcome<MagFit>::refuse("the XY points do not determine an ellipse (they lie on a line "
                                   "or a point): turn the vehicle about its vertical axis");
  }
  const Eigen::VectorXd c = svd.solve(ones);
  if (!(c[0] > 0.0 && c[1] > 0.0)) {
    return Outcome<MagFit>::refuse("the XY points are not on an ellipse (algebraic fit gave a "
                                   "hyperbola): turn the vehicle through a full, steady circle");
  }
  const double l0 = -c[2] / (2.0 * c[0]), k0 = -c[3] / (2.0 * c[1]);
  const double g = 1.0 + c[0] * l0 * l0 + c[1] * k0 * k0;
  Eigen::VectorXd x(4);
  x << l0, k0, std::sqrt(c[0] / g), std::sqrt(c[1] / g);

  EllipseResidual functor(pts);
  Eigen::LevenbergMarquardt<EllipseResidual> lm(functor);
  lm.setMaxfev(200);
  lm.minimize(x);
  if (!x.allFinite() || !(x[2] > 0.0 && x[3] > 0.0)) {
    return Outcome<MagFit>::refuse("the ellipse fit did not converge: record a full turn");
  }

  MagFit fit;
  fit.model = MagModel::k2d;
  fit.design_conditioning = conditioning;
  fit.lm_iterations = static_cast<int>(lm.iterations());
  const double a_uT = rms / x[2], b_uT = rms / x[3];
  fit.semi_axes_uT = {a_uT, b_uT, 0.0};
  fit.fitted_radius_uT = std::sqrt(a_uT * b_uT);
  fit.radius_uT = radius_uT > 0.0 ? radius_uT : fit.fitted_radius_uT;
  fit.cal.offset_uT = {centre.x() + rms * x[0], centre.y() + rms * x[1], 0.0};
  fit.cal.soft_iron = Eigen::Vector3d(fit.radius_uT / a_uT, fit.radius_uT / b_uT, 1.0).asDiagonal();

  const Eigen::Vector3d centre3(fit.cal.offset_uT.x(), fit.cal.offset_uT.y(), 0.0);
  const double coverage = circle_coverage(raw_uT, centre3);
  if (coverage < kMinCircleCoverage2d) {
    return Outcome<MagFit>::refuse("too little rotation: the XY readings cover only " +
                                   fmt(coverage * 360.0, 0) + " deg of the circle (need " +
                                   fmt(kMinCircleCoverage2d * 360.0, 0) +
                                   "): turn the vehicle through at least one full circle");
  }
  return Outcome<MagFit>::ok(fit);
}

std::vector<double> radial_residuals_uT(const MagFit& fit, const Points& raw_uT) {
  std::vector<double> r;
  r.reserve(raw_uT.size());
  for (const auto& p : raw_uT) {
    const Eigen::Vector3d m = fit.cal.apply(p);
    r.push_back((fit.model == MagModel::k2d ? m.head<2>().norm() : m.norm()) - fit.radius_uT);
  }
  return r;
}

}  // namespace insd::calibration
