// The config most reliability tests run: one fault_source named "imu" and the steady estimator.
// Plain text, so that the in-process tests (service_harness.hpp) and the ones that run the insd
// binary (cli_faults_test.cpp) build it the same way.
#pragma once

#include <string>

namespace insd::test {

// `source_keys`: the source's own keys, one "key = value" a line (samples, fast, fault, ...).
inline std::string imu_fault_source(const std::string& source_keys) {
  return "[[source]]\nplugin = \"fault_source\"\nname = \"imu\"\n" + source_keys +
         "\n[estimator]\nprimary = \"steady_est\"\n";
}

// A source that sends in real time until the run is stopped.
inline constexpr const char* kRealTimeForEver = "samples = 0\nfast = false\n";

}  // namespace insd::test
