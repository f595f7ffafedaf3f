// EstimatorSet: the estimators one supervisor runs, by role (primary, optional fallback), as the
// supervisor, the state keeper and the estimator stage all see them. A view: whoever loaded the
// plugins owns them (the service, a test, a benchmark) and keeps them alive while a set points
// at them.
//
//   plugin  the estimator itself: its learnt state is exported and imported directly
//   driven  what the supervisor calls every cycle: the plugin, or the exception guard around it
//   guard   that guard, whose fault counts the diagnostics report (null when unguarded)
//   name    the configured plugin name, published as NavState.estimator
#pragma once

#include "insd/plugin.hpp"

namespace insd::core {

class GuardedEstimator;

struct EstimatorRole {
  Estimator* plugin = nullptr;
  Estimator* driven = nullptr;
  const GuardedEstimator* guard = nullptr;
  const char* name = "";

  explicit operator bool() const { return plugin != nullptr; }
};

struct EstimatorSet {
  EstimatorRole primary;
  EstimatorRole fallback;  // absent (null plugin) when none is configured

  // Estimators built in code (tests, benchmarks), driven without a guard.
  static EstimatorSet unguarded(Estimator* primary, const char* primary_name, Estimator* fallback = nullptr,
                                const char* fallback_name = "") {
    return EstimatorSet{{primary, primary, nullptr, primary_name}, {fallback, fallback, nullptr, fallback_name}};
  }
};

}  // namespace insd::core
