// Small helpers both vehicles' run loops share. Private to the sim plugin.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "insd/records.hpp"

namespace insd::sim {

// An independent, reproducible random stream per sensor, so changing one sensor's rate or
// options leaves the others' noise unchanged.
inline std::mt19937_64 stream(std::uint64_t random_seed, std::uint64_t which) {
  std::seed_seq seq{static_cast<std::uint32_t>(random_seed), static_cast<std::uint32_t>(random_seed >> 32),
                    static_cast<std::uint32_t>(which)};
  return std::mt19937_64(seq);
}

// Time of the k-th sample of a stream at rate_hz from t0_ns, without accumulated rounding.
inline std::int64_t sample_time_ns(std::int64_t t0_ns, std::uint64_t k, double rate_hz) {
  return t0_ns + std::llround(static_cast<double>(k) * 1e9 / rate_hz);
}

inline Vec3 to_arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace insd::sim
