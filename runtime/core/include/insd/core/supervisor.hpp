// Supervisor: runs a primary and an optional fallback estimator side by side, checks the
// primary's health every cycle, and publishes the active one's estimate.
//
// Health of the primary (each a FailoverReason): finite attitude and no numerical fault reported
// by the estimator itself (a filter that caught a NaN and re-aligned), unit quaternion, attitude
// variance positive and below its limit (heading exempt while no magnetometer observes it), innovation test ratios not persistently above the limit
// (exponential average over the window; both the accelerometer and magnetometer ratio must be
// high, since rejecting one disturbed sensor is healthy behaviour), agreement with the fallback
// within an angle for a time, and its own update time.
//
// On failure the output switches to the fallback and the primary is re-initialised from the
// fallback's state (again whenever a check fails while it is out, disagreement included: a
// filter whose gates reject every measurement would not come back by itself); after
// `recovery_s` of continuous health it takes over again. Each switch
// starts a short blend (the published attitude carries the offset between the old and the new
// estimate and lets it decay to zero over `blend_s`), so the attitude an autopilot sees is
// continuous. Times are the estimates' own validity times, so lockstep runs are deterministic.
//
// Handing over to the fallback at a failover: the fallback takes over with the primary's heading and gyro
// biases as they were before the disagreement window (a few fixed slots of the two estimates,
// kept every cycle the primary is healthy and published; the newest one older than
// `disagreement_s` is used), so a primary that was failing slowly inside the window hands over
// none of it; the tilt stays the fallback's own (only its heading is turned, about NED down, by
// the primary-minus-fallback heading of that slot). Through Estimator::reinitialise.
//
// Real-time: no allocation, no locks; force_failover() may be called from any thread.
#pragma once

#include <atomic>
#include <cstdint>

#include <Eigen/Geometry>

#include "insd/config/service_config.hpp"
#include "insd/core/estimator_set.hpp"
#include "insd/plugin.hpp"

namespace insd::core {

// The configurable thresholds come from [estimator.supervisor]; their defaults are written once,
// in the option declaration (runtime_options.cpp): a default-constructed SupervisorParams holds
// them, so no number here repeats one.
struct SupervisorParams {
  SupervisorParams() : SupervisorParams(config::supervisor_defaults()) {}
  // In lockstep there are no update-time verdicts: the output must not depend on how fast the
  // machine is.
  explicit SupervisorParams(const config::SupervisorConfig& c, bool lockstep = false);

  double disagreement_rad;
  double disagreement_s;
  double recovery_s;
  double max_update_ns;
  double innovation_window_s;
  double innovation_limit;
  double variance_limit_rad2 = 1.0;  // not configurable
  double blend_s = 1.0;              // not configurable
};

class Supervisor {
 public:
  // Drives each role's `driven` estimator. The fallback may be absent (then the primary is
  // always published, its health still reported). The estimators must outlive the supervisor.
  Supervisor(const EstimatorSet& estimators, const SupervisorParams& params);

  void on_imu(const ImuSample& s);
  void on_mag(const MagSample& s);
  void on_gnss(const GnssFix& f);
  void on_baro(const BaroSample& s);

  // After the cycle's records: evaluates health, switches if needed, fills the published estimate.
  void output(NavState& out);

  // Test hook and operator request: switch to the fallback at the next output().
  void force_failover() { forced_.store(true, std::memory_order_relaxed); }

  std::uint8_t active() const { return active_; }
  std::uint16_t failovers() const { return failovers_; }
  // Discontinuities the supervisor made in what it publishes: every switch of estimator and
  // every re-initialisation of the estimator being published (the stage's reset_counter).
  std::uint32_t published_resets() const { return published_resets_; }
  FailoverReason last_reason() const { return last_reason_; }
  std::uint32_t primary_health() const { return primary_state_.health; }
  std::uint32_t fallback_health() const { return fallback_state_.health; }
  bool has_fallback() const { return fallback_ != nullptr; }
  const EstimatorSet& estimators() const { return estimators_; }

  // The health verdict on one estimate (exposed for tests).
  FailoverReason check(const NavState& primary, const NavState* fallback, double dt_s);

 private:
  void switch_to(std::uint8_t which, FailoverReason why, const NavState& from_state);
  void keep_handover(const NavState& primary, const NavState& fallback);
  void hand_over_to_fallback();

  // The primary's heading (as an offset from the fallback's) and gyro biases, as they were.
  struct Handover {
    std::int64_t t_ns = 0;
    double heading_offset_rad = 0.0;  // primary minus fallback heading, wrapped to +-pi
    Vec3 gyro_bias_rad_s{};
    bool valid = false;
  };
  static constexpr std::size_t kHandoverSlots = 8;  // one every disagreement_s / 4: 2 windows
  Handover handover_[kHandoverSlots]{};
  std::size_t handover_next_ = 0;
  std::int64_t handover_last_ns_ = 0;

  EstimatorSet estimators_;
  Estimator* primary_;   // estimators_.primary.driven
  Estimator* fallback_;  // estimators_.fallback.driven (null: none)
  char primary_name_[kEstimatorNameLen] = {};
  char fallback_name_[kEstimatorNameLen] = {};
  SupervisorParams params_;

  NavState primary_state_{};
  NavState fallback_state_{};
  std::uint8_t active_ = 0;
  std::uint16_t failovers_ = 0;
  std::uint32_t published_resets_ = 0;
  FailoverReason last_reason_ = FailoverReason::kNone;
  std::atomic<bool> forced_{false};

  std::int64_t last_t_ns_ = 0;
  double innovation_avg_ = 0.0;
  double disagreement_for_s_ = 0.0;
  // Since start the primary has flagged the magnetometer's field disturbed / has gone a whole
  // disagreement window with the field seen and not flagged. Refused and never used: its heading
  // apart from the fallback's is not held against it (check()).
  bool primary_refused_the_field_ = false;
  bool primary_used_the_field_ = false;
  double field_clean_for_s_ = 0.0;
  double healthy_for_s_ = 0.0;
  int slow_updates_ = 0;
  std::int64_t max_update_ns_this_cycle_ = 0;

  Eigen::Quaterniond blend_offset_ = Eigen::Quaterniond::Identity();
  double blend_left_s_ = 0.0;
  Eigen::Quaterniond last_published_ = Eigen::Quaterniond::Identity();
  bool published_any_ = false;
};

}  // namespace insd::core
