// CLOCK_MONOTONIC in nanoseconds: the clock every record is stamped with.
#pragma once

#include <cstdint>

namespace insd::imu_io {

std::int64_t monotonic_now_ns();

}  // namespace insd::imu_io
