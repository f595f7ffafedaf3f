// Magnetometer calibration as insd-calibrate runs it: choose the model the data can determine,
// fit it, reject outliers (robustly, by the median absolute deviation of the radial residual,
// and refit), and report the quality: residuals and the field norm's spread before and after.
//
// Model choice (`auto`): 3-D when the readings are not flat (thinnest principal spread >= 20 %
// of the widest) and cover >= 20 % of the sphere of directions; else 2-D when the readings lie
// near a plane whose normal is within 30 deg of the chip's Z (a vehicle turning on the ground,
// the seed's case); else a refusal that says how to move the device.
#pragma once

#include <string>
#include <vector>

#include "insd/calibration/mag_fit.hpp"

namespace insd::calibration {

enum class ModelChoice { kAuto, k2d, k3d };

struct MagOptions {
  ModelChoice model = ModelChoice::kAuto;
  double field_uT = 0.0;        // target radius (<= 0: fitted mean radius); 2-D: horizontal part
  double outlier_sigmas = 4.0;  // reject |r - median| > this * 1.4826 * MAD
  int max_rejection_rounds = 3;
};

struct MagReport {
  MagFit fit;
  std::string model_reason;     // why this model (auto) or "requested"
  std::size_t n_points = 0;
  std::size_t n_outliers = 0;
  std::vector<bool> inlier;     // per input point
  double coverage = 0.0;        // 3-D: sphere; 2-D: circle (fraction 0..1), after calibration
  double flatness_ratio = 0.0;  // thinnest / widest principal spread of the raw readings
  double residual_rms_uT = 0.0, residual_max_uT = 0.0;  // inliers
  // std(|m|)/mean(|m|) over the inliers (2-D: XY norm), raw and calibrated.
  double norm_spread_before = 0.0, norm_spread_after = 0.0;
};

Outcome<MagReport> calibrate_mag(const Points& raw_uT, const MagOptions& options = {});

}  // namespace insd::calibration
