// Health of the last updates of an EKF core, as data (mapped onto NavState HealthFlags by the
// plugin), with the innovation test ratios behind the decisions (> 1 means rejected).
#pragma once

namespace insd::attitude {

struct EkfHealth {
  bool initialising = true;        // no accelerometer sample yet
  bool heading_initialised = false;
  bool accel_rejected = false;
  bool accel_down_weighted = false;
  bool mag_rejected = false;
  bool mag_disturbed = false;
  bool at_rest = false;
  bool numerical_fault = false;    // a non-finite state was caught and the filter re-aligned
  bool covariance_bound = false;   // a variance hit its bound
  double accel_test_ratio = 0.0;
  double mag_test_ratio = 0.0;
};

}  // namespace insd::attitude
