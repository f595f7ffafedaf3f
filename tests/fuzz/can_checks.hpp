// What every CAN fuzz target checks of the mbed frame assembler's output: at most kMaxOutput
// records per frame, only IMU, magnetometer and barometer records (protocol 2's IMU_BARO), and
// time order across all of them (the
// SourceContext contract: records are pushed in timestamp order).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <limits>

#include "insd/records.hpp"

namespace insd::fuzz {

class RecordOrderCheck {
 public:
  void operator()(const insd::SensorRecord& r) {
    if (r.kind != insd::RecordKind::kImu && r.kind != insd::RecordKind::kMag && r.kind != insd::RecordKind::kBaro)
      std::abort();
    const std::int64_t t = r.t_ns();
    if (t < last_t_ns_) std::abort();
    last_t_ns_ = t;
  }

 private:
  std::int64_t last_t_ns_ = std::numeric_limits<std::int64_t>::min();
};

}  // namespace insd::fuzz
