// Contains an estimator plugin's exceptions on the real-time thread.
//
// The supervisor holds this wrapper instead of the plugin. An exception from on_imu/on_mag/
// on_gnss/output/reinitialise is caught here, never reaches the estimator loop, and makes the
// estimator *unhealthy*: until the supervisor re-initialises it, it is fed nothing and its
// output is a non-finite attitude flagged kHealthNumericalFault, which the supervisor's health
// check turns into a failover to the fallback (FailoverReason::kNonFinite). So no hook in the
// supervisor is needed, and a plugin that throws on every sample costs one exception a cycle.
//
// Reporting: the real-time thread only counts and keeps the first message in a fixed buffer;
// take_first_report() hands it, once, to a non-real-time thread that logs it.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "insd/plugin.hpp"

namespace insd::core {

class GuardedEstimator final : public Estimator {
 public:
  GuardedEstimator(Estimator& inner, std::string name) : inner_(inner), name_(std::move(name)) {}

  Status configure(const PluginConfig& config) override;
  void on_imu(const ImuSample& sample) override;
  void on_mag(const MagSample& sample) override;
  void on_gnss(const GnssFix& fix) override;
  void on_baro(const BaroSample& sample) override;
  void output(NavState& out) const override;
  void reinitialise(const NavState& from) override;

  std::uint32_t faults() const { return faults_.load(std::memory_order_relaxed); }
  const std::string& name() const { return name_; }
  // Non-real-time thread: the first fault's text ("on_imu: <what>") the first time it is asked
  // after that fault, "" otherwise.
  std::string take_first_report();

 private:
  template <class Call>
  void guarded(const char* where, Call&& call) const;
  void fault(const char* where, const char* what) const;

  Estimator& inner_;
  std::string name_;
  mutable bool faulted_ = false;
  mutable std::int64_t last_t_ns_ = 0;
  mutable std::atomic<std::uint32_t> faults_{0};
  mutable char first_message_[160] = {};
  mutable std::atomic<bool> message_ready_{false};
  bool reported_ = false;  // reader side
};

}  // namespace insd::core
