// Displacements on the local position (NavState::odom_ned_m, nav0's odom_x/y/z): what a vehicle
// measures of its own motion, not where it is. Rests come from the truth (speed below
// kRestSpeed_m_s for at least kMinRest_s):
//   - between the first and the last rest: the local position's displacement (from the end of the
//     first rest to the end of the last) against the truth's over the same times, its length and
//     the norm of the vector error;
//   - at rest: the largest movement of the local position from where each rest began, and beside
//     it the absolute position's (which follows the receiver's wander).
// All NaN where the recording has no local position or the truth no rest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "insd/eval/estimate_track.hpp"

namespace insd::eval {

struct TruthSample;

struct DisplacementScores {
  std::size_t rests = 0;
  double true_m = kNaN, measured_m = kNaN, error_m = kNaN;  // first rest -> last rest
  double rest_drift_max_m = kNaN;           // local position, largest movement within a rest
  double rest_drift_absolute_max_m = kNaN;  // the same of the absolute position (p_ned_m)
};

inline constexpr double kRestSpeed_m_s = 0.01;
inline constexpr double kMinRest_s = 1.0;

DisplacementScores score_displacement(const std::vector<TruthSample>& truth, const EstimateTrack& estimate,
                                      std::int64_t time_offset_ns);

}  // namespace insd::eval
