// Scores an estimate against a data set's ground truth.
//
// The truth is first brought to the estimate's convention (q body -> NED, position NED from the
// data set's [origin]); the estimate is sampled at each truth timestamp (slerp). Scored samples are
// those with a finite truth quaternion, `moving` set, and an estimate on both sides.
//   - attitude (every metric): BROAD's total / heading / inclination RMSE (attitude_error.hpp)
//   - navigation truth: horizontal / vertical position RMSE and max, from the estimate's WGS-84
//     columns against the truth placed with the data set's origin (so the estimator's own origin,
//     usually its first fix, is not an error); velocity RMSE (norm of the NED error); roll, pitch
//     and heading RMSE (ZYX Euler, heading wrapped)
//   - height above take-off RMSE and max, navigation truth only: the estimate's own
//     height_above_takeoff column against the truth's height above its first sample with a
//     position, -(p_D - p_D(first)) (a data set starts on the ground, before take-off). Scored
//     only where the estimate has the value; none at all leaves it NaN ("n/a"), never 0.
//   - mean NEES of attitude (3 dof, world-axis variances) and position (3 dof) where the
//     recording has the variances.
// A frame mismatch is reported instead of scored: body frames that disagree and cannot be
// converted, or a median inclination error so large that the two quaternions cannot be
// referenced to the same vertical (ENU-referenced quaternions, a flipped body axis).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "insd/asl/asl_streams.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/eval/displacement.hpp"
#include "insd/eval/estimate_track.hpp"

namespace insd::eval {

struct TruthSample {
  std::int64_t t_ns = 0;
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body -> NED
  bool attitude_valid = false;
  Vec3 p_ned_m = kNaN3;  // from the data set's origin
  Vec3 v_ned_m_s = kNaN3;
  bool moving = true;
};

// The truth table of a data set in insd's convention (world ENU -> NED; body unchanged).
std::vector<TruthSample> truth_in_ned(const asl::TruthTable& table, const asl::DatasetInfo& info);

struct Scores {
  std::string metric;          // "broad" or "navigation"
  std::size_t truth_samples = 0;
  std::size_t scored = 0;      // samples that entered the attitude RMSE
  double total_rmse_deg = kNaN, heading_rmse_deg = kNaN, inclination_rmse_deg = kNaN;
  // navigation truth only (NaN otherwise)
  std::size_t position_scored = 0;
  double horizontal_rmse_m = kNaN, horizontal_max_m = kNaN;
  double vertical_rmse_m = kNaN, vertical_max_m = kNaN;
  double velocity_rmse_m_s = kNaN;
  double roll_rmse_deg = kNaN, pitch_rmse_deg = kNaN, yaw_rmse_deg = kNaN;
  std::size_t height_scored = 0;  // samples with an estimated height above take-off
  double height_above_takeoff_rmse_m = kNaN, height_above_takeoff_max_m = kNaN;
  // NaN when the recording carries no variances
  double nees_attitude = kNaN, nees_position = kNaN;
};

// One scored sample, for plots.
struct ErrorPoint {
  double t_s = 0.0;  // from the first truth sample
  double total_deg = 0.0, heading_deg = 0.0, inclination_deg = 0.0;
  double horizontal_m = kNaN, vertical_m = kNaN, height_above_takeoff_m = kNaN;  // errors
  double est_n_m = kNaN, est_e_m = kNaN, truth_n_m = kNaN, truth_e_m = kNaN;
};

struct EvalOptions {
  std::int64_t time_offset_ns = 0;              // subtracted from estimate times
  double mismatch_inclination_deg = 60.0;       // median inclination error that means "frames differ"
  BodyFrame estimate_body_frame = BodyFrame::kFrd;
  bool estimate_body_frame_known = false;       // from the recording's dataset.toml
};

struct Evaluation {
  bool ok = false;
  std::string problem;  // why nothing was scored (frame mismatch, no overlap), when !ok
  Scores scores;
  DisplacementScores displacement;  // on the local position (displacement.hpp)
  std::vector<ErrorPoint> series;
};

Evaluation evaluate(const std::vector<TruthSample>& truth, const asl::DatasetInfo& info,
                    const EstimateTrack& estimate, const EvalOptions& options = {});

// A WGS-84 position (degrees, ellipsoidal metres) in NED metres from the data set's [origin], the
// frame of a navigation truth's position.
Eigen::Vector3d ned_from_origin(const asl::DatasetInfo& info, double lat_deg, double lon_deg, double alt_m);

}  // namespace insd::eval
