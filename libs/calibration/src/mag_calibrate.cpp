#include "insd/calibration/mag_calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit_common.hpp"

namespace insd::calibration {
namespace {

constexpr double kMaxPlaneTiltFromZ_deg = 30.0;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

Outcome<MagFit> fit_model(MagModel model, const Points& pts, double field_uT) {
  return model == MagModel::k3d ? fit_ellipsoid_3d(pts, field_uT) : fit_ellipse_2d(pts, field_uT);
}

Points select(const Points& pts, const std::vector<bool>& keep) {
  Points out;
  out.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (keep[i]) out.push_back(pts[i]);
  return out;
}

// The fit runs on at most this many points, evenly strided through the recording: a minute at
// 300 Hz adds no information over 4000 readings but costs seconds of SVD and LM iterations.
constexpr std::size_t kMaxFitPoints = 4000;

Points decimate(const Points& pts) {
  if (pts.size() <= kMaxFitPoints) return pts;
  Points out;
  out.reserve(kMaxFitPoints);
  for (std::size_t k = 0; k < kMaxFitPoints; ++k) out.push_back(pts[k * pts.size() / kMaxFitPoints]);
  return out;
}

}  // namespace

Outcome<MagReport> calibrate_mag(const Points& raw_uT, const MagOptions& options) {
  using detail::fmt;
  MagReport report;
  report.n_points = raw_uT.size();
  const CloudShape shape = cloud_shape(raw_uT);
  report.flatness_ratio = shape.flatness_ratio();

  MagModel model = MagModel::k3d;
  Outcome<MagFit> fit = Outcome<MagFit>::refuse("no fit");
  if (options.model == ModelChoice::k3d) {
    fit = fit_ellipsoid_3d(decimate(raw_uT), options.field_uT);
    report.model_reason = "3-D model requested (--model 3d)";
  } else if (options.model == ModelChoice::k2d) {
    model = MagModel::k2d;
    fit = fit_ellipse_2d(decimate(raw_uT), options.field_uT);
    report.model_reason = "2-D model requested (--model 2d)";
  } else {
    fit = fit_ellipsoid_3d(decimate(raw_uT), options.field_uT);
    if (fit) {
      report.model_reason = "3-D: the readings span " +
                            fmt(100.0 * sphere_coverage(raw_uT, shape.centroid), 0) +
                            " % of the sphere and their thinnest spread is " +
                            fmt(100.0 * report.flatness_ratio, 0) +
                            " % of the widest, enough to determine hard and soft iron in 3-D";
    } else {
      const double tilt_deg = std::acos(std::min(1.0, std::abs(shape.thinnest_axis.z()))) * 180.0 / std::numbers::pi;
      if (tilt_deg > kMaxPlaneTiltFromZ_deg) {
        return Outcome<MagReport>::refuse(
            fit.refusal + "; and the 2-D model does not apply either: the readings' plane is " +
            fmt(tilt_deg, 0) + " deg from the chip's XY plane (the 2-D model assumes turning about Z)");
      }
      model = MagModel::k2d;
      const std::string why3d = fit.refusal;
      fit = fit_ellipse_2d(decimate(raw_uT), options.field_uT);
      report.model_reason = "2-D (eq. 10): the 3-D model is not determined (" + why3d +
                            "); the readings' plane is " + fmt(tilt_deg, 0) +
                            " deg from XY, as for a vehicle turning on the ground";
    }
  }
  if (!fit) return Outcome<MagReport>::refuse(fit.refusal);

  report.inlier.assign(raw_uT.size(), true);
  for (int round = 0; round < options.max_rejection_rounds; ++round) {
    const std::vector<double> r = radial_residuals_uT(*fit, raw_uT);
    std::vector<double> inlier_r;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (report.inlier[i]) inlier_r.push_back(r[i]);
    const double med = median(inlier_r);
    for (double& v : inlier_r) v = std::abs(v - med);
    // A floor on sigma: noise-free data would otherwise reject on rounding error.
    const double sigma = std::max(1.4826 * median(inlier_r), 1e-3 * fit->radius_uT);
    std::vector<bool> keep(r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      keep[i] = std::abs(r[i] - med) <= options.outlier_sigmas * sigma;
    if (keep == report.inlier) break;
    Outcome<MagFit> refit = fit_model(model, decimate(select(raw_uT, keep)), options.field_uT);
    if (!refit) {
      return Outcome<MagReport>::refuse("after rejecting outliers: " + refit.refusal);
    }
    report.inlier = std::move(keep);
    fit = std::move(refit);
  }

  report.fit = *fit;
  const Points inliers = select(raw_uT, report.inlier);
  report.n_outliers = raw_uT.size() - inliers.size();
  Points calibrated;
  calibrated.reserve(inliers.size());
  for (const auto& p : inliers) calibrated.push_back(report.fit.cal.apply(p));
  const bool xy_only = model == MagModel::k2d;
  report.coverage = xy_only ? circle_coverage(calibrated, Eigen::Vector3d::Zero())
                            : sphere_coverage(calibrated, Eigen::Vector3d::Zero());
  double ss = 0.0;
  for (double r : radial_residuals_uT(report.fit, inliers)) {
    ss += r * r;
    report.residual_max_uT = std::max(report.residual_max_uT, std::abs(r));
  }
  report.residual_rms_uT = inliers.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(inliers.size()));
  report.norm_spread_before = norm_relative_spread(inliers, xy_only);
  report.norm_spread_after = norm_relative_spread(calibrated, xy_only);
  return Outcome<MagReport>::ok(std::move(report));
}

}  // namespace insd::calibration
