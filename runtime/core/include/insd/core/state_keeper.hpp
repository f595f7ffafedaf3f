// StateKeeper: keeps the estimators' learnt state (state.hpp) across restarts of the service.
//
//   start (main thread)      restore(): read the state file, give each estimator its entry
//   every cycle (estimator)  capture(): export_state() of primary and fallback into a seqlock
//   every tick (main)        tick(): once a save period, write the newest capture to the file
//   clean exit (main)        save_final(): after the estimator thread has stopped
//
// The estimator thread only copies a few hundred bytes into LatestValue: no allocation, no lock,
// no I/O. The file work (state_store.hpp) happens on the main thread. A refused file (corrupt,
// truncated, foreign, writable by others) is reported once, naming it, and ignored: the
// estimators start cold, as without a state file, and the next save replaces it.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "insd/config/service_config.hpp"
#include "insd/core/estimator_set.hpp"
#include "insd/core/latest_value.hpp"
#include "insd/core/state_store.hpp"
#include "insd/plugin.hpp"

namespace insd::core {

struct StateKeeperParams {
  std::string path;             // "" = disabled: every call does nothing
  double save_period_s = 60.0;
  std::string source_identity;  // which IMU the biases belong to (imu_identity())
  // The loaded plugin's version for an estimator name (recorded in and checked against the file).
  std::function<std::string(const std::string& plugin)> version_of;
};

// "plugin/name" of a source plus the options that name its device (bus, address, interface...),
// so a state learnt on one IMU is never applied to another.
std::string imu_identity(std::string_view plugin, std::string_view name, const toml::table& options);

class StateKeeper {
 public:
  explicit StateKeeper(StateKeeperParams params) : p_(std::move(params)) {}
  bool enabled() const { return !p_.path.empty(); }

  // Main thread, after configure() and before the first sample. Returns how many estimators
  // took a saved state.
  int restore(const EstimatorSet& estimators);
  // Estimator thread, every cycle. Real-time: copies only.
  void capture(const EstimatorSet& estimators) noexcept;
  // Main thread: saves the newest capture when a save period has passed since the last save.
  void tick(std::int64_t now_ns);
  // Main thread, once the estimator thread has stopped: capture from the estimators and save.
  void save_final(const EstimatorSet& estimators);

  std::uint64_t saves() const { return saves_; }
  std::uint64_t save_failures() const { return save_failures_; }
  const std::string& last_error() const { return last_error_; }

 private:
  struct Captured {
    std::uint32_t have = 0;  // bit i: states[i] was exported
    std::uint32_t reserved = 0;
    EstimatorState states[kSavedEstimators]{};
  };
  bool save(const Captured& c);

  StateKeeperParams p_;
  LatestValue<Captured> latest_;
  std::uint64_t saved_version_ = 0;
  std::int64_t last_save_ns_ = 0;
  std::uint64_t saves_ = 0;
  std::uint64_t save_failures_ = 0;
  std::string last_error_;
};

// The keeper a service configuration asks for ([runtime] state_file, state_save_period_s; the
// IMU is the first source, whose records the estimators' biases describe). Plugin versions come
// from `loader`, which must outlive the keeper. Disabled when state_file is "".
std::unique_ptr<StateKeeper> make_state_keeper(const config::ServiceConfig& config,
                                               loader::PluginLoader& loader);

}  // namespace insd::core
