// The 2-D and 3-D magnetometer fits on synthetic distorted spheres, and their refusals.
#include <gtest/gtest.h>

#include "insd/calibration/mag_calibrate.hpp"
#include "insd/calibration/mag_fit.hpp"
#include "synthetic_points.hpp"

using namespace insd::calibration;
using synth::Distortion;
using synth::distorted_points;

namespace {
constexpr double kField_uT = 29.5;
}

TEST(EllipsoidFit, RecoversOffsetAndSoftIronFromNoisySphere) {
  const Distortion d;
  const Points pts = distorted_points(d, kField_uT, 2000, 0.3);
  const auto fit = fit_ellipsoid_3d(pts, kField_uT);
  ASSERT_TRUE(fit) << fit.refusal;
  // Tolerances: 0.3 uT noise on 2000 points; a tenth of a uT and half a percent are ~5 sigma.
  EXPECT_LT((fit->cal.offset_uT - d.offset_uT).norm(), 0.1);
  EXPECT_LT((fit->cal.soft_iron - d.soft_iron).cwiseAbs().maxCoeff(), 0.005);
  EXPECT_EQ(fit->model, MagModel::k3d);
}

TEST(EllipsoidFit, IsExactOnNoiseFreeData) {
  const Distortion d;
  const auto fit = fit_ellipsoid_3d(distorted_points(d, kField_uT, 500, 0.0), kField_uT);
  ASSERT_TRUE(fit) << fit.refusal;
  EXPECT_LT((fit->cal.offset_uT - d.offset_uT).norm(), 1e-6);
  EXPECT_LT((fit->cal.soft_iron - d.soft_iron).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(EllipsoidFit, DefaultRadiusIsTheFittedMeanRadius) {
  const Distortion d;
  const auto fit = fit_ellipsoid_3d(distorted_points(d, kField_uT, 500, 0.0));
  ASSERT_TRUE(fit) << fit.refusal;
  EXPECT_DOUBLE_EQ(fit->radius_uT, fit->fitted_radius_uT);
  // S^-1 maps the unit... sphere of radius R to the ellipsoid; its volume ratio is det(S^-1).
  EXPECT_NEAR(fit->fitted_radius_uT, kField_uT * std::cbrt(d.soft_iron.inverse().determinant()), 1e-6);
  EXPECT_NEAR(fit->cal.soft_iron.determinant(), 1.0, 1e-9);
}

TEST(EllipsoidFit, RecoversFromAPartialCapOfDirections) {
  // Elevations -30..+60 deg only, as a hand rotation that never points one face down.
  const Distortion d;
  const auto fit = fit_ellipsoid_3d(distorted_points(d, kField_uT, 2000, 0.3, -30.0, 60.0), kField_uT);
  ASSERT_TRUE(fit) << fit.refusal;
  EXPECT_LT((fit->cal.offset_uT - d.offset_uT).norm(), 0.5);
  EXPECT_LT((fit->cal.soft_iron - d.soft_iron).cwiseAbs().maxCoeff(), 0.02);
}

TEST(EllipsoidFit, RefusesAPlaneOnly) {
  const auto fit = fit_ellipsoid_3d(distorted_points(Distortion{}, kField_uT, 1000, 0.3, 0.0, 0.0));
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.refusal.find("plane"), std::string::npos) << fit.refusal;
}

TEST(EllipsoidFit, RefusesTooFewPoints) {
  const auto fit = fit_ellipsoid_3d(distorted_points(Distortion{}, kField_uT, 20, 0.3));
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.refusal.find("at least"), std::string::npos) << fit.refusal;
}

TEST(EllipsoidFit, RefusesIdenticalPoints) {
  const Points same(500, Eigen::Vector3d(10.0, -3.0, 40.0));
  const auto fit = fit_ellipsoid_3d(same);
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.refusal.find("identical"), std::string::npos) << fit.refusal;
}

TEST(EllipsoidFit, RefusesTooLittleRotation) {
  // A 20-degree cap around one direction: neither flat nor covering the sphere.
  const auto fit = fit_ellipsoid_3d(distorted_points(Distortion{}, kField_uT, 1000, 0.3, 70.0, 90.0));
  ASSERT_FALSE(fit);
  EXPECT_FALSE(fit.refusal.empty());
}

Distortion planar_distortion() {
  Distortion d;
  d.soft_iron = Eigen::Vector3d(0.93, 1.06, 1.0).asDiagonal();
  return d;
}

TEST(EllipseFit2d, RecoversEq10OffsetAndAxisScales) {
  const Distortion d = planar_distortion();
  // A vehicle turning on level ground: the field's horizontal part turns, its vertical part stays.
  const auto fit = fit_ellipse_2d(distorted_points(d, kField_uT, 1000, 0.3, 20.0, 20.0),
                                  kField_uT * std::cos(20.0 * std::numbers::pi / 180.0));
  ASSERT_TRUE(fit) << fit.refusal;
  EXPECT_NEAR(fit->cal.offset_uT.x(), d.offset_uT.x(), 0.1);
  EXPECT_NEAR(fit->cal.offset_uT.y(), d.offset_uT.y(), 0.1);
  EXPECT_NEAR(fit->cal.soft_iron(0, 0), 0.93, 0.005);
  EXPECT_NEAR(fit->cal.soft_iron(1, 1), 1.06, 0.005);
  EXPECT_EQ(fit->cal.soft_iron(0, 1), 0.0);  // eq. (10) has no rotation
  EXPECT_EQ(fit->model, MagModel::k2d);
}

TEST(EllipseFit2d, RefusesAQuarterTurn) {
  Points pts = distorted_points(planar_distortion(), kField_uT, 400, 0.0, 0.0, 0.0);
  // Keep only headings in one quadrant of the true field.
  const Distortion d = planar_distortion();
  Points quarter;
  for (const auto& p : pts) {
    const Eigen::Vector3d f = d.soft_iron * (p - d.offset_uT);
    if (f.x() > 0.0 && f.y() > 0.0) quarter.push_back(p);
  }
  const auto fit = fit_ellipse_2d(quarter);
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.refusal.find("too little rotation"), std::string::npos) << fit.refusal;
}

TEST(EllipseFit2d, RefusesIdenticalPoints) {
  const auto fit = fit_ellipse_2d(Points(100, Eigen::Vector3d(1.0, 2.0, 3.0)));
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.refusal.find("identical"), std::string::npos) << fit.refusal;
}

TEST(EllipseFit2d, RefusesTooFewPoints) {
  const auto fit = fit_ellipse_2d(distorted_points(planar_distortion(), kField_uT, 8, 0.0, 0.0, 0.0));
  ASSERT_FALSE(fit);
}

TEST(MagCalibrate, AutoChoosesThreeDForASphere) {
  const auto r = calibrate_mag(distorted_points(Distortion{}, kField_uT, 2000, 0.3));
  ASSERT_TRUE(r) << r.refusal;
  EXPECT_EQ(r->fit.model, MagModel::k3d);
  EXPECT_LT(r->norm_spread_after, 0.25 * r->norm_spread_before);
  EXPECT_GT(r->coverage, 0.9);
}

TEST(MagCalibrate, AutoChoosesTwoDForLevelTurning) {
  const auto r = calibrate_mag(distorted_points(planar_distortion(), kField_uT, 1000, 0.3, 20.0, 20.0));
  ASSERT_TRUE(r) << r.refusal;
  EXPECT_EQ(r->fit.model, MagModel::k2d);
  EXPECT_NE(r->model_reason.find("plane"), std::string::npos) << r->model_reason;
}

TEST(MagCalibrate, AutoRefusesRotationAboutXOnly) {
  Points pts;
  for (const auto& p : distorted_points(Distortion{}, kField_uT, 1000, 0.3, 0.0, 0.0))
    pts.emplace_back(p.z(), p.y(), p.x());  // the circle now lies in the YZ plane
  const auto r = calibrate_mag(pts);
  ASSERT_FALSE(r);
  EXPECT_NE(r.refusal.find("2-D model does not apply"), std::string::npos) << r.refusal;
}

TEST(MagCalibrate, RejectsOutliersAndStillRecoversTheModel) {
  const Distortion d;
  Points pts = distorted_points(d, kField_uT, 2000, 0.3);
  // 2 % disturbed readings, 40 % off the ellipsoid radially (a magnet passing by).
  for (std::size_t i = 0; i < pts.size(); i += 50) pts[i] = d.offset_uT + 1.4 * (pts[i] - d.offset_uT);
  const auto r = calibrate_mag(pts, {.model = ModelChoice::k3d, .field_uT = kField_uT});
  ASSERT_TRUE(r) << r.refusal;
  EXPECT_GE(r->n_outliers, 40u);
  EXPECT_LT(r->n_outliers, 60u);  // and few good readings with them
  EXPECT_LT((r->fit.cal.offset_uT - d.offset_uT).norm(), 0.15);
  EXPECT_LT(r->residual_rms_uT, 0.6);
}
