#include "insd/core/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "insd/fixed_name.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/time.hpp"

namespace insd::core {
namespace {

// The angle between the two estimates' gravity directions in the body: their tilts' difference,
// whatever their headings.
double tilt_between(const Eigen::Quaterniond& a_nb, const Eigen::Quaterniond& b_nb) {
  const Eigen::Vector3d down_a = a_nb.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d down_b = b_nb.conjugate() * Eigen::Vector3d::UnitZ();
  return std::atan2(down_a.cross(down_b).norm(), down_a.dot(down_b));
}

bool finite_attitude(const NavState& s) {
  for (double v : s.q_nb)
    if (!std::isfinite(v)) return false;
  for (double v : s.euler_rad)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

SupervisorParams::SupervisorParams(const config::SupervisorConfig& c, bool lockstep)
    : disagreement_rad(navmath::deg_to_rad(c.disagreement_deg)),
      disagreement_s(c.disagreement_s),
      recovery_s(c.recovery_s),
      max_update_ns(lockstep ? std::numeric_limits<double>::infinity() : c.max_update_us * 1e3),
      innovation_window_s(c.innovation_window_s),
      innovation_limit(c.innovation_limit) {}

Supervisor::Supervisor(const EstimatorSet& estimators, const SupervisorParams& params)
    : estimators_(estimators),
      primary_(estimators.primary.driven),
      fallback_(estimators.fallback.driven),
      params_(params) {
  copy_name(primary_name_, estimators.primary.name);
  copy_name(fallback_name_, estimators.fallback.name);
}

void Supervisor::on_imu(const ImuSample& s) {
  const std::int64_t t0 = monotonic_ns();
  primary_->on_imu(s);
  max_update_ns_this_cycle_ = std::max(max_update_ns_this_cycle_, monotonic_ns() - t0);
  if (fallback_) fallback_->on_imu(s);
}

void Supervisor::on_mag(const MagSample& s) {
  primary_->on_mag(s);
  if (fallback_) fallback_->on_mag(s);
}

void Supervisor::on_gnss(const GnssFix& f) {
  primary_->on_gnss(f);
  if (fallback_) fallback_->on_gnss(f);
}

void Supervisor::on_baro(const BaroSample& s) {
  primary_->on_baro(s);
  if (fallback_) fallback_->on_baro(s);
}

FailoverReason Supervisor::check(const NavState& p, const NavState* f, double dt_s) {
  if (!finite_attitude(p)) return FailoverReason::kNonFinite;
  // A real filter catches a non-finite state itself and restarts from the accelerometer: its
  // output is finite again, but it has lost its heading and bias, so it is no longer trusted.
  if (p.health & kHealthNumericalFault) return FailoverReason::kNonFinite;
  const double norm = std::sqrt(p.q_nb[0] * p.q_nb[0] + p.q_nb[1] * p.q_nb[1] +
                                p.q_nb[2] * p.q_nb[2] + p.q_nb[3] * p.q_nb[3]);
  if (std::abs(norm - 1.0) > 1e-3) return FailoverReason::kQuaternionNorm;
  for (int i = 0; i < 3; ++i) {
    // NaN means "not reported"; a reported variance must be positive and below the limit. At the
    // limit counts: a filter that bounds its own covariance pins a blown-up variance there. The
    // heading variance (about D) may grow while no magnetometer observes heading.
    const double v = p.att_var_rad2[static_cast<std::size_t>(i)];
    if (std::isnan(v) || (i == 2 && (p.health & kHealthNoMag))) continue;
    if (!(v > 0.0) || v >= params_.variance_limit_rad2 || std::isinf(v)) return FailoverReason::kCovariance;
  }

  // Innovations: the smaller of the two ratios, averaged over the window.
  double ratio = -1.0;
  if (std::isfinite(p.accel_test_ratio)) ratio = static_cast<double>(p.accel_test_ratio);
  if (std::isfinite(p.mag_test_ratio))
    ratio = ratio < 0.0 ? static_cast<double>(p.mag_test_ratio) : std::min(ratio, static_cast<double>(p.mag_test_ratio));
  if (ratio >= 0.0 && dt_s > 0.0) {
    const double alpha = std::min(1.0, dt_s / params_.innovation_window_s);
    innovation_avg_ += alpha * (ratio - innovation_avg_);
    if (innovation_avg_ > params_.innovation_limit) return FailoverReason::kInnovations;
  }

  if (f != nullptr && finite_attitude(*f) && !(p.health & kHealthInitialising) &&
      !(f->health & kHealthInitialising)) {
    // The fallback's heading is the magnetometer's. A primary that has refused that field as
    // disturbed and never used it since start (a compass left uncalibrated, a start inside a
    // steel hangar) keeps its heading from elsewhere, and their headings differ by the
    // disturbance, which says nothing against the primary: only their tilts are compared until it
    // uses the field (uncalibrated, the fallback followed the field 9-13 deg off and the primary
    // was failed over four times in 35 s). A primary that used the field and then refuses it is
    // judged whole: a stuck or mis-scaled gyro raises the same flag (its tilt moves the dip), and
    // the heading is how that shows. Used = a whole disagreement window with the field seen and
    // not flagged (an estimator may flag nothing in its first cycles, before its first field
    // update).
    if (p.health & kHealthMagDisturbed) {
      primary_refused_the_field_ = true;
      field_clean_for_s_ = 0.0;
    } else if (!(p.health & kHealthNoMag)) {
      field_clean_for_s_ += dt_s;
      if (field_clean_for_s_ >= params_.disagreement_s) primary_used_the_field_ = true;
    }
    const Eigen::Quaterniond qp = navmath::to_eigen(p.q_nb);
    const Eigen::Quaterniond qf = navmath::to_eigen(f->q_nb);
    const bool heading_excused = primary_refused_the_field_ && !primary_used_the_field_;
    const double angle = heading_excused ? tilt_between(qp, qf) : navmath::angle_between(qp, qf);
    disagreement_for_s_ = angle > params_.disagreement_rad ? disagreement_for_s_ + dt_s : 0.0;
    if (disagreement_for_s_ > params_.disagreement_s) return FailoverReason::kDisagreement;
  }

  // A few slow updates in a row, not one: a single page fault or interrupt is not a sick filter.
  slow_updates_ = static_cast<double>(max_update_ns_this_cycle_) > params_.max_update_ns ? slow_updates_ + 1 : 0;
  if (slow_updates_ >= 5) return FailoverReason::kUpdateTime;
  return FailoverReason::kNone;
}

void Supervisor::switch_to(std::uint8_t which, FailoverReason why, const NavState& from_state) {
  active_ = which;
  last_reason_ = why;
  ++failovers_;
  ++published_resets_;
  // Keep the published attitude continuous: carry the jump as an offset that decays.
  if (published_any_) {
    blend_offset_ = last_published_ * navmath::to_eigen(from_state.q_nb).conjugate();
    blend_left_s_ = params_.blend_s;
  }
  innovation_avg_ = 0.0;
  disagreement_for_s_ = 0.0;
  healthy_for_s_ = 0.0;
  slow_updates_ = 0;
}

// Every cycle the primary is healthy and published, a slot every quarter disagreement window.
void Supervisor::keep_handover(const NavState& p, const NavState& f) {
  const auto every_ns = static_cast<std::int64_t>(params_.disagreement_s * 0.25e9);
  if (handover_last_ns_ != 0 && p.t_ns - handover_last_ns_ < every_ns) return;
  if ((p.health | f.health) & kHealthInitialising) return;
  const Vec3 bias = p.gyro_bias_rad_s;
  const bool finite_bias = std::isfinite(bias[0]) && std::isfinite(bias[1]) && std::isfinite(bias[2]);
  Handover& h = handover_[handover_next_];
  h.t_ns = p.t_ns;
  const double yaw_p = navmath::euler_from_quat(navmath::to_eigen(p.q_nb))[2];
  const double yaw_f = navmath::euler_from_quat(navmath::to_eigen(f.q_nb))[2];
  h.heading_offset_rad = std::remainder(yaw_p - yaw_f, 2.0 * M_PI);
  h.gyro_bias_rad_s = finite_bias ? bias : f.gyro_bias_rad_s;
  h.valid = std::isfinite(h.heading_offset_rad);
  handover_next_ = (handover_next_ + 1) % kHandoverSlots;
  handover_last_ns_ = p.t_ns;
}

// At a failover: the fallback's own estimate, turned to the primary's heading of before the
// window and given its gyro biases. Without such a slot (a failover in the first seconds) the
// fallback goes on from its own state. The slots are spent: the next failover needs a healthy primary again.
void Supervisor::hand_over_to_fallback() {
  const std::int64_t now_ns = fallback_state_.t_ns;
  const auto window_ns = static_cast<std::int64_t>(params_.disagreement_s * 1e9);
  const Handover* best = nullptr;
  for (const Handover& h : handover_)
    if (h.valid && now_ns - h.t_ns >= window_ns && (best == nullptr || h.t_ns > best->t_ns)) best = &h;
  if (best != nullptr) {
    NavState handover = fallback_state_;
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(best->heading_offset_rad, Eigen::Vector3d::UnitZ()));
    const Eigen::Quaterniond q = (turn * navmath::to_eigen(fallback_state_.q_nb)).normalized();
    handover.q_nb = navmath::to_array(q);
    handover.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
    handover.gyro_bias_rad_s = best->gyro_bias_rad_s;
    fallback_->reinitialise(handover);
    fallback_->output(fallback_state_);
  }
  for (Handover& h : handover_) h.valid = false;
  handover_last_ns_ = 0;
}

void Supervisor::output(NavState& out) {
  primary_->output(primary_state_);
  if (fallback_) fallback_->output(fallback_state_);

  const std::int64_t t_ns = primary_state_.t_ns;
  const double dt_s = last_t_ns_ != 0 && t_ns > last_t_ns_ ? static_cast<double>(t_ns - last_t_ns_) * 1e-9 : 0.0;
  last_t_ns_ = t_ns;

  FailoverReason verdict = check(primary_state_, fallback_ ? &fallback_state_ : nullptr, dt_s);
  max_update_ns_this_cycle_ = 0;
  if (forced_.exchange(false, std::memory_order_relaxed)) verdict = FailoverReason::kForced;

  if (fallback_) {
    if (active_ == 0 && verdict == FailoverReason::kNone) keep_handover(primary_state_, fallback_state_);
    if (active_ == 0 && verdict != FailoverReason::kNone) {
      hand_over_to_fallback();
      switch_to(1, verdict, fallback_state_);
      primary_->reinitialise(fallback_state_);
      primary_->output(primary_state_);
    } else if (active_ == 1) {
      healthy_for_s_ = verdict == FailoverReason::kNone ? healthy_for_s_ + dt_s : 0.0;
      if (verdict != FailoverReason::kNone) {
        // Still sick (or drifted away again): start it again from the fallback rather than let it
        // wander; a filter whose gates now reject every measurement would never come back alone.
        primary_->reinitialise(fallback_state_);
        primary_->output(primary_state_);
      }
      if (healthy_for_s_ >= params_.recovery_s) switch_to(0, FailoverReason::kRecovered, primary_state_);
    }
  }

  const NavState& chosen = active_ == 0 ? primary_state_ : fallback_state_;
  out = chosen;
  // The local position never jumps at a switch: it is always the primary's, which keeps running
  // beside the fallback and keeps its local position through a reinitialisation (the INS's,
  // ins/local_position.hpp); a fallback without one (the complementary: no position) has none.
  if (std::isfinite(primary_state_.odom_ned_m[0])) {
    out.odom_ned_m = primary_state_.odom_ned_m;
    out.odom_var_m2 = primary_state_.odom_var_m2;
  }
  Eigen::Quaterniond q = navmath::to_eigen(chosen.q_nb);
  if (blend_left_s_ > 0.0) {
    const double w = blend_left_s_ / params_.blend_s;
    q = (Eigen::Quaterniond::Identity().slerp(w, blend_offset_) * q).normalized();
    blend_left_s_ -= dt_s;
    out.q_nb = navmath::to_array(q);
    out.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
  }
  if (finite_attitude(out)) {
    last_published_ = q;
    published_any_ = true;
  }
  out.active = active_;
  out.failovers = failovers_;
  out.failover_reason = static_cast<std::uint8_t>(last_reason_);
  copy_name(out.estimator, active_ == 0 ? primary_name_ : fallback_name_);
}

}  // namespace insd::core
