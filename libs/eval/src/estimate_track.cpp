#include "insd/eval/estimate_track.hpp"

#include <algorithm>

#include "insd/navmath/rotation.hpp"

namespace insd::eval {

namespace {
Vec3 lerp(const Vec3& a, const Vec3& b, double f) {
  return {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f};
}
}  // namespace

EstimateTrack::EstimateTrack(std::vector<EstimateSample> samples, std::int64_t max_gap_ns)
    : samples_(std::move(samples)), max_gap_ns_(max_gap_ns) {
  std::stable_sort(samples_.begin(), samples_.end(),
                   [](const EstimateSample& a, const EstimateSample& b) { return a.t_ns < b.t_ns; });
}

std::optional<EstimateSample> EstimateTrack::at(std::int64_t t_ns) const {
  if (samples_.empty() || t_ns < samples_.front().t_ns || t_ns > samples_.back().t_ns) return std::nullopt;
  const auto hi = std::lower_bound(samples_.begin(), samples_.end(), t_ns,
                                   [](const EstimateSample& s, std::int64_t t) { return s.t_ns < t; });
  if (hi->t_ns == t_ns) return *hi;
  const EstimateSample& b = *hi;
  const EstimateSample& a = *(hi - 1);
  if (b.t_ns - a.t_ns > max_gap_ns_) return std::nullopt;
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  EstimateSample out;
  out.t_ns = t_ns;
  out.q_nb = navmath::to_array(navmath::to_eigen(a.q_nb).normalized().slerp(f, navmath::to_eigen(b.q_nb).normalized()));
  out.p_ned_m = lerp(a.p_ned_m, b.p_ned_m, f);
  out.v_ned_m_s = lerp(a.v_ned_m_s, b.v_ned_m_s, f);
  out.lla = lerp(a.lla, b.lla, f);  // fine over one output period (metres apart)
  out.att_var_rad2 = lerp(a.att_var_rad2, b.att_var_rad2, f);
  out.pos_var_m2 = lerp(a.pos_var_m2, b.pos_var_m2, f);
  out.odom_ned_m = lerp(a.odom_ned_m, b.odom_ned_m, f);
  out.height_above_takeoff_m = a.height_above_takeoff_m + (b.height_above_takeoff_m - a.height_above_takeoff_m) * f;
  return out;
}

}  // namespace insd::eval
