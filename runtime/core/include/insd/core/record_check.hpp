// The runtime's own check of every sensor record a source pushes, before its ring: a plugin's
// bug or a sensor's glitch (NaN, Inf, a value no sensor can read) is refused and counted there,
// so no estimator ever sees it, whatever the plugin did or did not check itself.
//
// Two checks, both on the source's thread, wait-free and allocation-free:
//   - values: every number finite and physically possible (bounds below, generous enough for
//     any real MEMS part or receiver, so they catch garbage, not a hard manoeuvre);
//   - time (TimeGate): a stream's timestamps never go backwards, and a single record far ahead
//     of the stream (a corrupt timestamp) is refused. A jump far ahead that kConfirmRecords
//     records in a row agree on is a real gap (an outage, a clock step) and is accepted from the
//     last of them on: only the records at the edge are lost, and the stream never locks
//     itself out; a burst of fewer corrupt timestamps is refused whole.
#pragma once

#include <cstdint>
#include <limits>

#include "insd/records.hpp"

namespace insd::core {

enum class RejectReason : std::uint8_t {
  kNone = 0,
  kNonFinite,    // NaN or Inf where a number is required
  kOutOfRange,   // a magnitude no sensor reads
  kTimeBackwards,
  kTimeFarAhead,
};

const char* reject_reason_name(RejectReason r);

// Bounds of a plausible record (body frame, SI units as in records.hpp).
struct RecordLimits {
  double gyro_rad_s = 200.0;      // ~11 500 deg/s: beyond every MEMS gyro's range
  double accel_m_s2 = 2000.0;     // ~200 g
  double mag_uT = 10'000.0;       // raw, before hard-iron removal
  double altitude_m = 100'000.0;  // |height| for a fix
  double speed_m_s = 2'000.0;
  // Barometers: beyond the widest part's range (the MS5611 reads 1000..120000 Pa, -40..85 degC),
  // so a reading outside is a corrupt one, not weather or altitude.
  double pressure_min_pa = 100.0;
  double pressure_max_pa = 120'000.0;
  double temperature_min_degc = -60.0;
  double temperature_max_degc = 100.0;
};

// kNone when the record's values may reach an estimator. NaN is allowed only where records.hpp
// says it marks "not known" (GNSS fields of a fix without them, truth fields not provided).
RejectReason check_record_values(const SensorRecord& r, const RecordLimits& limits = {});

class TimeGate {
 public:
  // A timestamp more than this ahead of the stream's last accepted one is suspect.
  static constexpr std::int64_t kFarAheadNs = 10'000'000'000;
  static constexpr int kConfirmRecords = 3;

  // kNone when the record with time t_ns is accepted (and becomes the stream's time).
  RejectReason admit(std::int64_t t_ns);
  std::int64_t last_ns() const { return last_ns_; }

 private:
  static constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_ns_ = kNone;
  std::int64_t suspect_ns_ = kNone;  // the latest far-ahead record awaiting confirmation
  int suspect_records_ = 0;          // how many agree on its time so far
};

}  // namespace insd::core
