// An estimate over time, read from a recording, that can be sampled at the truth's timestamps:
// quaternions by slerp, vectors linearly. Samples further apart than `max_gap_ns` are not bridged
// (an estimate that stopped is not invented).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "insd/records.hpp"

namespace insd::eval {

struct EstimateSample {
  std::int64_t t_ns = 0;
  Quat q_nb{1.0, 0.0, 0.0, 0.0};  // body -> NED
  Vec3 p_ned_m = kNaN3;           // from the estimator's own origin
  Vec3 v_ned_m_s = kNaN3;
  Vec3 lla = kNaN3;               // lat deg, lon deg, alt m (WGS-84)
  Vec3 att_var_rad2 = kNaN3;      // about N, E, D
  Vec3 pos_var_m2 = kNaN3;        // N, E, D
  double height_above_takeoff_m = kNaN;  // positive up; NaN where the estimator publishes none
  Vec3 odom_ned_m = kNaN3;        // the local position (NED from its start point), NaN if none
};

class EstimateTrack {
 public:
  EstimateTrack() = default;
  explicit EstimateTrack(std::vector<EstimateSample> samples, std::int64_t max_gap_ns = 1'000'000'000);

  // nullopt before the first sample, after the last, or inside a gap.
  std::optional<EstimateSample> at(std::int64_t t_ns) const;
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  const std::vector<EstimateSample>& samples() const { return samples_; }

 private:
  std::vector<EstimateSample> samples_;
  std::int64_t max_gap_ns_ = 1'000'000'000;
};

}  // namespace insd::eval
