// CLOCK_MONOTONIC in nanoseconds: the clock every record is stamped with (insd/time.hpp, under
// the name the drivers and their tests use).
#pragma once

#include <cstdint>

#include "insd/time.hpp"

namespace insd::imu_io {

inline std::int64_t monotonic_now_ns() { return insd::monotonic_ns(); }

}  // namespace insd::imu_io
