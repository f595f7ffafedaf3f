#include "insd/eval/displacement.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Core>

#include "insd/eval/evaluate.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::eval {

namespace {

struct Rest {
  std::size_t first = 0, last = 0;  // truth indices, inclusive
};

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

// The truth's speed: its velocity, else from its positions.
double speed_at(const std::vector<TruthSample>& t, std::size_t i) {
  if (finite(t[i].v_ned_m_s)) return navmath::to_eigen(t[i].v_ned_m_s).norm();
  const std::size_t j = i + 1 < t.size() ? i + 1 : i, k = i > 0 ? i - 1 : i;
  if (j == k || !finite(t[j].p_ned_m) || !finite(t[k].p_ned_m)) return kNaN;
  const double dt_s = static_cast<double>(t[j].t_ns - t[k].t_ns) * 1e-9;
  return (navmath::to_eigen(t[j].p_ned_m) - navmath::to_eigen(t[k].p_ned_m)).norm() / dt_s;
}

std::vector<Rest> rests_of(const std::vector<TruthSample>& t) {
  std::vector<Rest> out;
  std::optional<std::size_t> start;
  auto close = [&](std::size_t last) {
    if (start && static_cast<double>(t[last].t_ns - t[*start].t_ns) * 1e-9 >= kMinRest_s) {
      out.push_back({*start, last});
    }
    start.reset();
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool still = speed_at(t, i) < kRestSpeed_m_s;  // false for NaN
    if (still && !start) start = i;
    if (!still && start) close(i - 1);
  }
  if (start) close(t.size() - 1);
  return out;
}

}  // namespace

DisplacementScores score_displacement(const std::vector<TruthSample>& truth, const EstimateTrack& estimate,
                                      std::int64_t time_offset_ns) {
  DisplacementScores s;
  const std::vector<Rest> rests = rests_of(truth);
  s.rests = rests.size();
  auto est_at = [&](std::size_t i) { return estimate.at(truth[i].t_ns + time_offset_ns); };
  double drift = 0.0, drift_abs = 0.0;
  bool any = false, any_abs = false;
  for (const Rest& r : rests) {
    std::optional<Eigen::Vector3d> o0, p0;
    for (std::size_t i = r.first; i <= r.last; ++i) {
      const std::optional<EstimateSample> e = est_at(i);
      if (!e) continue;
      if (finite(e->odom_ned_m)) {
        const Eigen::Vector3d o = navmath::to_eigen(e->odom_ned_m);
        if (!o0) o0 = o;
        drift = std::max(drift, (o - *o0).norm());
        any = true;
      }
      if (finite(e->p_ned_m)) {
        const Eigen::Vector3d p = navmath::to_eigen(e->p_ned_m);
        if (!p0) p0 = p;
        drift_abs = std::max(drift_abs, (p - *p0).norm());
        any_abs = true;
      }
    }
  }
  if (any) s.rest_drift_max_m = drift;
  if (any_abs) s.rest_drift_absolute_max_m = drift_abs;
  if (rests.size() < 2) return s;
  const std::size_t a = rests.front().last, b = rests.back().last;
  const std::optional<EstimateSample> ea = est_at(a), eb = est_at(b);
  if (!ea || !eb || !finite(ea->odom_ned_m) || !finite(eb->odom_ned_m) || !finite(truth[a].p_ned_m) ||
      !finite(truth[b].p_ned_m)) {
    return s;
  }
  const Eigen::Vector3d measured = navmath::to_eigen(eb->odom_ned_m) - navmath::to_eigen(ea->odom_ned_m);
  const Eigen::Vector3d actual = navmath::to_eigen(truth[b].p_ned_m) - navmath::to_eigen(truth[a].p_ned_m);
  s.true_m = actual.norm();
  s.measured_m = measured.norm();
  s.error_m = (measured - actual).norm();
  return s;
}

}  // namespace insd::eval
