// Maps a record's monotonic acquisition time to UTC for the stamps other machines read.
//
// UTC has one owner, the runtime (core/utc_mapping.hpp), which stamps every NavState: once a
// NavState carries UTC, its utc_ns - t_ns offset is used for every record, raw samples included,
// and the stamp says where it came from (GNSS time under kNavUtcFromGnss, else the wall clock).
// Only before the first such estimate does the sink read the wall clock itself: the offset
// realtime - monotonic, sampled now, added to the record's t_ns.
#pragma once

#include <cstdint>

#include "insd/records.hpp"
#include "insd/time.hpp"

namespace insd::dds {

enum class UtcSource : std::uint8_t { kUnknown = 0, kRealtime = 1, kGnss = 2 };  // = insd::msg UTC_*

struct Utc {
  std::int64_t utc_ns = 0;
  UtcSource source = UtcSource::kUnknown;
};

class UtcClock {
 public:
  // Re-reads CLOCK_REALTIME - CLOCK_MONOTONIC (two vDSO calls).
  void refresh_realtime();
  // Takes the runtime's UTC mapping from an estimate that carries UTC.
  void observe(const NavState& nav);
  Utc at(std::int64_t t_mono_ns) const;
  bool gnss_known() const { return estimate_source_ == UtcSource::kGnss; }

 private:
  std::int64_t realtime_offset_ns_ = 0;
  bool realtime_known_ = false;
  std::int64_t estimate_offset_ns_ = 0;               // utc_ns - t_ns of the latest estimate
  UtcSource estimate_source_ = UtcSource::kUnknown;  // kUnknown: none seen yet
};

// Monotonic and realtime clocks, in ns (insd/time.hpp, under the names the DDS tools use).
inline std::int64_t monotonic_now_ns() { return insd::monotonic_ns(); }
inline std::int64_t realtime_now_ns() { return insd::realtime_ns(); }

}  // namespace insd::dds
