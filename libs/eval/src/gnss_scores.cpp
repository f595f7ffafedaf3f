#include "insd/eval/gnss_scores.hpp"

#include <algorithm>
#include <cmath>

namespace insd::eval {

namespace {

constexpr std::int64_t kTruthMaxGapNs = 1'000'000'000;
// A receiver's latency is tens of milliseconds; a declared UTC start further than this from the
// reception times is not this data set's clock (a simulator that stamps the epoch itself).
constexpr std::int64_t kUtcAgreementNs = 500'000'000;
constexpr std::int64_t kGapEndWindowNs = 1'000'000'000;

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

bool has_utc(const GnssFix& f, const asl::DatasetInfo& info) {
  return info.gnss_utc_start_ns != 0 && f.utc_ns != 0 && (f.flags & kGnssHasUtcDate) != 0;
}

// Whether the fixes' UTC, through the declared gnss_time_utc_start, is the data set's clock: the
// median of (UTC time - reception time) over the fixes must be a plausible latency.
bool utc_is_the_clock(const std::vector<GnssFix>& fixes, const asl::DatasetInfo& info, std::int64_t offset_ns) {
  std::vector<std::int64_t> lag;
  for (const GnssFix& f : fixes) {
    if (has_utc(f, info)) lag.push_back(f.utc_ns - info.gnss_utc_start_ns - (f.t_ns - offset_ns));
  }
  if (lag.empty()) return false;
  const auto mid = lag.begin() + static_cast<std::ptrdiff_t>(lag.size() / 2);
  std::nth_element(lag.begin(), mid, lag.end());
  return std::llabs(*mid) <= kUtcAgreementNs;
}

// When the fix's position was true, on the data set's clock: its UTC where that is the clock (the
// reception time lags it by the receiver's latency), else when it arrived.
std::int64_t fix_time_ns(const GnssFix& f, const asl::DatasetInfo& info, std::int64_t offset_ns, bool by_utc) {
  if (by_utc && has_utc(f, info)) return f.utc_ns - info.gnss_utc_start_ns;
  return f.t_ns - offset_ns;
}

double rms(double sum2, std::size_t n) { return n == 0 ? kNaN : std::sqrt(sum2 / static_cast<double>(n)); }

double max_or(double a, double b) { return std::isfinite(a) ? std::max(a, b) : b; }

// The estimate's horizontal error at its sample `e` (estimate clock), if it has a position and
// the truth one there.
std::optional<double> horizontal_error_m(const EstimateSample& e, const std::vector<TruthSample>& truth,
                                         const asl::DatasetInfo& info, std::int64_t estimate_offset_ns) {
  if (!finite(e.lla)) return std::nullopt;
  const std::optional<Eigen::Vector3d> p_true = truth_position_at(truth, e.t_ns - estimate_offset_ns);
  if (!p_true) return std::nullopt;
  return (ned_from_origin(info, e.lla[0], e.lla[1], e.lla[2]) - *p_true).head<2>().norm();
}

}  // namespace

bool valid_fix(const GnssFix& f) {
  return f.fix_type != FixType::kNone && std::isfinite(f.lat_deg) && std::isfinite(f.lon_deg);
}

std::optional<Eigen::Vector3d> truth_position_at(const std::vector<TruthSample>& truth, std::int64_t t_ns) {
  const auto hi = std::lower_bound(truth.begin(), truth.end(), t_ns,
                                   [](const TruthSample& s, std::int64_t t) { return s.t_ns < t; });
  if (hi == truth.end()) return std::nullopt;
  if (hi->t_ns == t_ns) {
    if (!finite(hi->p_ned_m)) return std::nullopt;
    return Eigen::Vector3d(hi->p_ned_m[0], hi->p_ned_m[1], hi->p_ned_m[2]);
  }
  if (hi == truth.begin()) return std::nullopt;
  const TruthSample& a = *(hi - 1);
  const TruthSample& b = *hi;
  if (b.t_ns - a.t_ns > kTruthMaxGapNs || !finite(a.p_ned_m) || !finite(b.p_ned_m)) return std::nullopt;
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const Eigen::Vector3d pa(a.p_ned_m[0], a.p_ned_m[1], a.p_ned_m[2]);
  const Eigen::Vector3d pb(b.p_ned_m[0], b.p_ned_m[1], b.p_ned_m[2]);
  return pa + (pb - pa) * f;
}

GnssScores score_gnss(const std::vector<TruthSample>& truth, const asl::DatasetInfo& info,
                      const std::vector<GnssFix>& fixes, const EstimateTrack& estimate,
                      const GnssScoreOptions& options) {
  GnssScores out;
  std::vector<GnssFix> valid;
  std::copy_if(fixes.begin(), fixes.end(), std::back_inserter(valid), valid_fix);
  out.fixes = valid.size();
  if (truth.empty() || !info.has_origin()) return out;
  const std::int64_t t0 = truth.front().t_ns;

  out.fix_time_from_utc = utc_is_the_clock(valid, info, options.fix_time_offset_ns);
  double h2 = 0.0, v2 = 0.0;
  std::size_t nv = 0;
  for (const GnssFix& f : valid) {
    const std::int64_t t_fix = fix_time_ns(f, info, options.fix_time_offset_ns, out.fix_time_from_utc);
    const std::optional<Eigen::Vector3d> p_true = truth_position_at(truth, t_fix);
    if (!p_true) continue;
    const double alt = std::isfinite(f.alt_hae_m) ? f.alt_hae_m : info.origin_alt_m;
    const Eigen::Vector3d d = ned_from_origin(info, f.lat_deg, f.lon_deg, alt) - *p_true;
    h2 += d.head<2>().squaredNorm();
    ++out.scored;
    if (std::isfinite(f.alt_hae_m)) {
      v2 += d.z() * d.z();
      ++nv;
    }
  }
  out.horizontal_rmse_m = rms(h2, out.scored);
  out.vertical_rmse_m = rms(v2, nv);

  const std::int64_t min_gap_ns = static_cast<std::int64_t>(std::llround(options.min_gap_s * 1e9));
  const std::vector<EstimateSample>& est = estimate.samples();
  for (std::size_t i = 1; i < valid.size(); ++i) {
    const std::int64_t last = valid[i - 1].t_ns - options.fix_time_offset_ns;
    const std::int64_t resume = valid[i].t_ns - options.fix_time_offset_ns;
    if (resume - last <= min_gap_ns) continue;
    GnssGap gap;
    gap.start_s = seconds(last - t0);
    gap.length_s = seconds(resume - last);
    // The estimate's last output before the guard, in estimate time.
    const std::int64_t before = resume - kGapEndGuardNs + options.estimate_time_offset_ns;
    const auto it = std::lower_bound(est.begin(), est.end(), before,
                                     [](const EstimateSample& s, std::int64_t t) { return s.t_ns < t; });
    if (it != est.begin()) {
      const EstimateSample& e = *(it - 1);
      const std::int64_t t_e = e.t_ns - options.estimate_time_offset_ns;
      const std::optional<double> err = horizontal_error_m(e, truth, info, options.estimate_time_offset_ns);
      if (resume - t_e <= kGapEndWindowNs && err) {
        gap.end_horizontal_error_m = *err;
        out.gap_end_max_m = max_or(out.gap_end_max_m, *err);
      }
    }
    const auto from = std::lower_bound(est.begin(), it, last + options.estimate_time_offset_ns,
                                       [](const EstimateSample& s, std::int64_t t) { return s.t_ns < t; });
    for (auto e = from; e != it; ++e) {
      if (const std::optional<double> err = horizontal_error_m(*e, truth, info, options.estimate_time_offset_ns)) {
        gap.max_horizontal_error_m = max_or(gap.max_horizontal_error_m, *err);
      }
    }
    if (std::isfinite(gap.max_horizontal_error_m)) out.gap_max_m = max_or(out.gap_max_m, gap.max_horizontal_error_m);
    out.gaps.push_back(gap);
  }
  if (!valid.empty()) {
    const std::int64_t first_fix = valid.front().t_ns - options.fix_time_offset_ns;
    const auto from = std::lower_bound(est.begin(), est.end(), first_fix + options.estimate_time_offset_ns,
                                       [](const EstimateSample& s, std::int64_t t) { return s.t_ns < t; });
    const auto first = std::find_if(from, est.end(), [](const EstimateSample& e) {
      return std::isfinite(e.lla[0]) && std::isfinite(e.lla[1]);
    });
    if (first != est.end()) {
      out.time_to_position_s = seconds(first->t_ns - options.estimate_time_offset_ns - first_fix);
    }
  }
  return out;
}

}  // namespace insd::eval
