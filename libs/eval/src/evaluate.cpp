#include "insd/eval/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "insd/eval/attitude_error.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::eval {

namespace {

using navmath::rad_to_deg;

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

class Rms {
 public:
  void add(double e) {
    sum2_ += e * e;
    max_ = std::max(max_, std::abs(e));
    ++n_;
  }
  double rms() const { return n_ == 0 ? kNaN : std::sqrt(sum2_ / static_cast<double>(n_)); }
  double max() const { return n_ == 0 ? kNaN : max_; }
  std::size_t count() const { return n_; }

 private:
  double sum2_ = 0.0, max_ = 0.0;
  std::size_t n_ = 0;
};

class Mean {
 public:
  void add(double x) {
    if (!std::isfinite(x)) return;  // samples without variances do not count
    sum_ += x;
    ++n_;
  }
  double mean() const { return n_ == 0 ? kNaN : sum_ / static_cast<double>(n_); }

 private:
  double sum_ = 0.0;
  std::size_t n_ = 0;
};

// Sum of e_i^2 / var_i; NaN unless every variance is finite and positive.
double nees(const Eigen::Vector3d& e, const Vec3& var) {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(var[i]) && var[i] > 0.0)) return kNaN;
    s += e[i] * e[i] / var[i];
  }
  return s;
}

// q_nb of the estimate re-expressed for the truth's body frame; false when not convertible.
bool to_truth_body(Eigen::Quaterniond& q, BodyFrame est, BodyFrame truth) {
  if (est == truth) return true;
  const bool convertible = (est == BodyFrame::kFrd || est == BodyFrame::kFlu) &&
                           (truth == BodyFrame::kFrd || truth == BodyFrame::kFlu);
  if (!convertible) return false;
  // v_est = C v_truth with C the fixed FRD<->FLU swap, so q for the truth's body is q * C.
  q = q * Eigen::Quaterniond(navmath::flu_from_frd());
  return true;
}

// Truth height reference: the first truth sample with a position (NaN without one).
double first_down_m(const std::vector<TruthSample>& truth) {
  for (const TruthSample& ts : truth) {
    if (finite(ts.p_ned_m)) return ts.p_ned_m[2];
  }
  return kNaN;
}

}  // namespace

Eigen::Vector3d ned_from_origin(const asl::DatasetInfo& info, double lat_deg, double lon_deg, double alt_m) {
  const navmath::wgs84::Geodetic origin{navmath::deg_to_rad(info.origin_lat_deg),
                                        navmath::deg_to_rad(info.origin_lon_deg), info.origin_alt_m};
  return navmath::wgs84::ned_from_geodetic(origin, {navmath::deg_to_rad(lat_deg), navmath::deg_to_rad(lon_deg), alt_m});
}

std::vector<TruthSample> truth_in_ned(const asl::TruthTable& table, const asl::DatasetInfo& info) {
  const bool enu = info.world_frame == asl::WorldFrame::kEnu;
  const Eigen::Matrix3d ned_from_enu = navmath::enu_from_ned();  // its own inverse
  std::vector<TruthSample> out;
  out.reserve(table.rows.size());
  for (const asl::TruthRow& r : table.rows) {
    TruthSample s;
    s.t_ns = r.t_ns;
    s.moving = r.moving;
    const Eigen::Quaterniond q = navmath::to_eigen(r.q);
    s.attitude_valid = std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) &&
                       std::isfinite(q.z()) && q.norm() > 0.5;
    if (s.attitude_valid) s.q_nb = enu ? navmath::ned_attitude_from_enu(q.normalized()) : q.normalized();
    if (table.has_position) {
      s.p_ned_m = enu ? navmath::to_array(ned_from_enu * navmath::to_eigen(r.p_m)) : r.p_m;
    }
    if (table.has_velocity) {
      s.v_ned_m_s = enu ? navmath::to_array(ned_from_enu * navmath::to_eigen(r.v_m_s)) : r.v_m_s;
    }
    out.push_back(s);
  }
  return out;
}

Evaluation evaluate(const std::vector<TruthSample>& truth, const asl::DatasetInfo& info,
                    const EstimateTrack& estimate, const EvalOptions& options) {
  Evaluation ev;
  ev.scores.metric = info.metric.empty() ? "broad" : info.metric;
  ev.scores.truth_samples = truth.size();
  if (options.estimate_body_frame_known) {
    Eigen::Quaterniond probe = Eigen::Quaterniond::Identity();
    if (!to_truth_body(probe, options.estimate_body_frame, info.body_frame)) {
      ev.problem = "frame mismatch: the estimate's body frame is " +
                   std::string(asl::to_string(options.estimate_body_frame)) + " but the truth's is " +
                   std::string(asl::to_string(info.body_frame)) + " (no fixed rotation between them)";
      return ev;
    }
  }
  if (estimate.empty()) {
    ev.problem = "the recording has no attitude estimate";
    return ev;
  }
  // Also where nothing moves (a static data set scores nothing else): the drift at rest.
  ev.displacement = score_displacement(truth, estimate, options.time_offset_ns);
  const bool navigation = ev.scores.metric == "navigation";
  const bool score_position = navigation && info.has_origin();
  const double takeoff_down_m = first_down_m(truth);

  Rms total, heading, incl, horiz, vert, vel, roll, pitch, yaw, height;
  Mean nees_att, nees_pos;
  std::vector<double> inclinations;
  const std::int64_t t0 = truth.empty() ? 0 : truth.front().t_ns;
  for (const TruthSample& ts : truth) {
    if (!ts.attitude_valid || !ts.moving) continue;
    const std::optional<EstimateSample> es = estimate.at(ts.t_ns + options.time_offset_ns);
    if (!es) continue;
    Eigen::Quaterniond q_est = navmath::to_eigen(es->q_nb).normalized();
    if (options.estimate_body_frame_known) to_truth_body(q_est, options.estimate_body_frame, info.body_frame);
    const AttitudeError e = broad_attitude_error(q_est, ts.q_nb);
    total.add(e.total_rad);
    heading.add(e.heading_rad);
    incl.add(e.inclination_rad);
    inclinations.push_back(e.inclination_rad);
    ErrorPoint pt;
    pt.t_s = static_cast<double>(ts.t_ns - t0) * 1e-9;
    pt.total_deg = rad_to_deg(e.total_rad);
    pt.heading_deg = rad_to_deg(e.heading_rad);
    pt.inclination_deg = rad_to_deg(e.inclination_rad);
    nees_att.add(nees(attitude_error_vector(q_est, ts.q_nb), es->att_var_rad2));
    if (navigation) {
      const Eigen::Vector3d eul_e = navmath::euler_from_quat(q_est);
      const Eigen::Vector3d eul_t = navmath::euler_from_quat(ts.q_nb);
      roll.add(rad_to_deg(navmath::wrap_pi(eul_e.x() - eul_t.x())));
      pitch.add(rad_to_deg(eul_e.y() - eul_t.y()));
      yaw.add(rad_to_deg(navmath::wrap_pi(eul_e.z() - eul_t.z())));
      if (finite(es->v_ned_m_s) && finite(ts.v_ned_m_s)) {
        vel.add((navmath::to_eigen(es->v_ned_m_s) - navmath::to_eigen(ts.v_ned_m_s)).norm());
      }
      if (std::isfinite(es->height_above_takeoff_m) && finite(ts.p_ned_m)) {
        pt.height_above_takeoff_m = es->height_above_takeoff_m + (ts.p_ned_m[2] - takeoff_down_m);
        height.add(pt.height_above_takeoff_m);
      }
      if (score_position && finite(es->lla) && finite(ts.p_ned_m)) {
        const Eigen::Vector3d p_est = ned_from_origin(info, es->lla[0], es->lla[1], es->lla[2]);
        const Eigen::Vector3d d = p_est - navmath::to_eigen(ts.p_ned_m);
        horiz.add(d.head<2>().norm());
        vert.add(d.z());
        pt.horizontal_m = d.head<2>().norm();
        pt.vertical_m = d.z();
        pt.est_n_m = p_est.x();
        pt.est_e_m = p_est.y();
        pt.truth_n_m = ts.p_ned_m[0];
        pt.truth_e_m = ts.p_ned_m[1];
        nees_pos.add(nees(d, es->pos_var_m2));
        ++ev.scores.position_scored;
      }
    }
    ev.series.push_back(pt);
  }
  ev.scores.scored = inclinations.size();
  if (inclinations.empty()) {
    const std::int64_t est_first = estimate.samples().front().t_ns - options.time_offset_ns;
    const std::int64_t est_last = estimate.samples().back().t_ns - options.time_offset_ns;
    const bool overlap = !truth.empty() && est_first <= truth.back().t_ns && est_last >= truth.front().t_ns;
    std::ostringstream msg;
    msg << "no sample to score: the estimate covers [" << est_first << ", " << est_last << "] ns";
    if (!truth.empty()) msg << ", the truth [" << truth.front().t_ns << ", " << truth.back().t_ns << "] ns";
    msg << (overlap ? " (no moving sample with a finite truth where they overlap)"
                    : " (a real-time recording must be aligned to the data set's clock)");
    ev.problem = msg.str();
    return ev;
  }
  std::nth_element(inclinations.begin(), inclinations.begin() + static_cast<std::ptrdiff_t>(inclinations.size() / 2),
                   inclinations.end());
  const double median_incl_deg = rad_to_deg(inclinations[inclinations.size() / 2]);
  if (median_incl_deg > options.mismatch_inclination_deg) {
    std::ostringstream msg;
    msg << "frame mismatch: the median inclination error is " << median_incl_deg
        << " deg, so the estimate and the truth do not share a vertical (ENU-referenced quaternions, "
           "or body frames that disagree?); not scored";
    ev.problem = msg.str();
    return ev;
  }
  Scores& s = ev.scores;
  s.total_rmse_deg = rad_to_deg(total.rms());
  s.heading_rmse_deg = rad_to_deg(heading.rms());
  s.inclination_rmse_deg = rad_to_deg(incl.rms());
  if (navigation) {
    s.horizontal_rmse_m = horiz.rms();
    s.horizontal_max_m = horiz.max();
    s.vertical_rmse_m = vert.rms();
    s.vertical_max_m = vert.max();
    s.velocity_rmse_m_s = vel.rms();
    s.roll_rmse_deg = roll.rms();
    s.pitch_rmse_deg = pitch.rms();
    s.yaw_rmse_deg = yaw.rms();
    s.height_scored = height.count();
    s.height_above_takeoff_rmse_m = height.rms();
    s.height_above_takeoff_max_m = height.max();
  }
  s.nees_attitude = nees_att.mean();
  s.nees_position = nees_pos.mean();
  ev.ok = true;
  return ev;
}

}  // namespace insd::eval
