// What an estimator knows that is worth keeping across a restart of insd.
//
// Sensor biases and the learnt magnetic field reference take minutes to converge; a service
// restarted in flight (crash, watchdog, update) that starts from zero bias flies on a drifting
// attitude until they have converged again. The runtime therefore asks each estimator for this
// small record every cycle (Estimator::export_state, on the real-time thread: a few copies), saves
// it to a file now and then from a non-real-time thread (runtime/core state_store), and hands it
// back at the next start (Estimator::import_state, before the first sample).
//
// Plain data, trivially copyable, fixed size: it crosses threads by copy and is written to disk
// as bytes (the file header carries a format version and the size of this struct, so a changed
// layout is refused rather than misread). Only the fields whose bit is in `valid` mean anything.
#pragma once

#include <cstdint>
#include <type_traits>

#include "insd/records.hpp"

namespace insd {

enum StateValidity : std::uint32_t {
  kStateGyroBias = 1u << 0,   // gyro_bias_rad_s
  kStateAccelBias = 1u << 1,  // accel_bias_m_s2
  kStateMagReference = 1u << 2,  // mag_ref_norm_uT and mag_ref_dip_rad (learnt, not the site's)
};

struct EstimatorState {
  char estimator[kEstimatorNameLen] = {};  // plugin name of the estimator that exported it
  std::uint32_t valid = 0;                 // StateValidity bits
  std::uint32_t reserved = 0;
  std::int64_t t_ns = 0;                   // validity time of the estimate it was taken from
  Vec3 gyro_bias_rad_s{};                  // body frame, subtracted from the measured rate
  Vec3 accel_bias_m_s2{};                  // body frame, subtracted from the measured force
  double mag_ref_norm_uT = 0.0;            // |B| of the Earth's field where the vehicle is
  double mag_ref_dip_rad = 0.0;            // its angle below the horizontal (positive down)
};

static_assert(std::is_trivially_copyable_v<EstimatorState>, "saved and restored as bytes");
static_assert(sizeof(EstimatorState) % 8 == 0, "no tail padding of unknown content on disk");

}  // namespace insd
