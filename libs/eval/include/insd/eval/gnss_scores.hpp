// The GNSS receiver as the estimate sees it, scored against a navigation truth:
//   - the raw GPS's own error: horizontal and vertical RMSE of each valid fix (finite latitude
//     and longitude, a 2D/3D fix) against the truth interpolated to the fix's time. That is its
//     UTC on the data set's clock (dataset.toml's gnss_time_utc_start) when the median of UTC
//     minus reception time over the fixes is a latency (within 0.5 s), else its reception time
//     (a simulator that stamps the epoch itself, or a declared start that is not this clock's).
//     Vertical uses the ellipsoidal height; a fix without one enters the horizontal only. This
//     is the bar an INS/GNSS estimate has to beat.
//   - the gaps in the fixes: every stretch longer than `min_gap_s` between two valid fixes (by
//     reception time). Per gap its start (the last fix before it, from the first truth sample),
//     its length, and the estimate's horizontal error at the gap's end: its last output in the
//     gap's final second that is more than kGapEndGuardNs before the fix that ends the gap (so it
//     cannot already include that fix), against the truth at that output's time. A gap whose last
//     second has no output, or no position, has a NaN error ("n/a"). Silence before the first
//     fix (alignment) and after the last one (no fix resumes) is not a gap. Beside it the largest
//     horizontal error of any output inside the gap (from the last fix to that same guard): what
//     the vehicle's position was worst off while it had no GNSS.
//   - the time to a position: from the first valid fix (its reception time) to the estimate's
//     first output with a position (finite latitude and longitude) at or after it; NaN when
//     there is none. An INS publishes no position before it has aligned, so this is the time it
//     took to align once GNSS was there.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "insd/asl/dataset_info.hpp"
#include "insd/eval/estimate_track.hpp"
#include "insd/eval/evaluate.hpp"
#include "insd/records.hpp"

namespace insd::eval {

inline constexpr std::int64_t kGapEndGuardNs = 20'000'000;

struct GnssGap {
  double start_s = 0.0;   // time of the last fix before the gap, from the first truth sample
  double length_s = 0.0;  // until the fix that ends it
  double end_horizontal_error_m = kNaN;
  double max_horizontal_error_m = kNaN;  // of any output inside the gap (NaN: none with a position)
};

struct GnssScores {
  std::size_t fixes = 0;          // valid fixes
  std::size_t scored = 0;         // of those, inside the truth's span (horizontal RMSE)
  double horizontal_rmse_m = kNaN, vertical_rmse_m = kNaN;
  bool fix_time_from_utc = false;  // the fixes were placed in time by their UTC, not their reception
  std::vector<GnssGap> gaps;
  double gap_end_max_m = kNaN;    // the largest end-of-gap horizontal error (NaN: no gap scored)
  double gap_max_m = kNaN;        // the largest horizontal error inside any gap
  double time_to_position_s = kNaN;  // first valid fix -> the estimate's first position
};

struct GnssScoreOptions {
  double min_gap_s = 2.0;
  std::int64_t fix_time_offset_ns = 0;       // subtracted from the fixes' reception times
  std::int64_t estimate_time_offset_ns = 0;  // subtracted from the estimate's times
};

bool valid_fix(const GnssFix& f);

// Linear interpolation of the truth position at t_ns; nullopt outside it or across a gap of over
// a second (or where a neighbour has no position).
std::optional<Eigen::Vector3d> truth_position_at(const std::vector<TruthSample>& truth, std::int64_t t_ns);

// Needs a navigation truth with an [origin]; otherwise returns the counts only.
GnssScores score_gnss(const std::vector<TruthSample>& truth, const asl::DatasetInfo& info,
                      const std::vector<GnssFix>& fixes, const EstimateTrack& estimate,
                      const GnssScoreOptions& options = {});

}  // namespace insd::eval
