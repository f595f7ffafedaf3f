// Maps a record's monotonic acquisition time to UTC for the stamps other machines read.
//
// Before the estimator knows GNSS time, UTC is CLOCK_REALTIME at acquisition: the offset
// realtime - monotonic, sampled now, added to the record's t_ns (the offset moves only when NTP
// steps or slews the clock). Once a NavState carries UTC from GNSS (kNavUtcFromGnss), its
// utc_ns - t_ns offset is used for every record, raw samples included, and the stamp says so.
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
  // Learns the GNSS offset from an estimate that carries GNSS UTC.
  void observe(const NavState& nav);
  Utc at(std::int64_t t_mono_ns) const;
  bool gnss_known() const { return gnss_known_; }

 private:
  std::int64_t realtime_offset_ns_ = 0;
  bool realtime_known_ = false;
  std::int64_t gnss_offset_ns_ = 0;
  bool gnss_known_ = false;
};

// Monotonic and realtime clocks, in ns (insd/time.hpp, under the names the DDS tools use).
inline std::int64_t monotonic_now_ns() { return insd::monotonic_ns(); }
inline std::int64_t realtime_now_ns() { return insd::realtime_ns(); }

}  // namespace insd::dds
