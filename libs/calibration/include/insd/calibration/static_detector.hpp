// Finds the still periods of a recording: consecutive blocks (rest.window_s, default 0.5 s) that
// the rest detector finds at rest (every axis's spread below the limits), merged, and kept when
// they last at least `min_duration_s`. The six-position calibration takes its positions from
// these, so a person simply turns the board and holds it, with no key press per position.
#pragma once

#include <span>
#include <vector>

#include "insd/calibration/rest_check.hpp"

namespace insd::calibration {

struct StaticSegment {
  std::int64_t t_begin_ns = 0, t_end_ns = 0;
  ImuStats stats;  // over the whole segment
};

struct StaticDetectorOptions {
  double min_duration_s = 2.0;
  navmath::RestConfig rest = kCalibrationRest;  // kBlockSpread, blocks of window_s
};

std::vector<StaticSegment> find_static_segments(std::span<const ImuSample> samples,
                                                const StaticDetectorOptions& options = {});

}  // namespace insd::calibration
