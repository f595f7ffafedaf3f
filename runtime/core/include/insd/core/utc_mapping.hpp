// UTC of the published estimates, derived in one place: the estimator stage stamps every
// NavState's utc_ns with it, estimators leave utc_ns alone, and sinks (the DDS stamps) take the
// mapping from the NavState they receive.
//
// A GNSS fix is valid at its epoch, which is before it arrived: epoch = t_ns - latency, with the
// latency its source declares (GnssFix::latency_ns: gps_nmea's `latency_ms` option, 0 for the
// simulator, which stamps the epoch itself, a data set's `gnss_latency_s`). A source that does
// not know its latency (-1) is taken at its reception time, so its UTC is late by that unknown
// latency. From the latest fix with a full date (kGnssHasUtcDate), UTC(t) = t + (utc - epoch).
// Before such a fix: CLOCK_REALTIME in real time, none (utc_ns = 0) in lockstep, whose t_ns are
// data time.
//
// Real-time safe: no allocation, two vDSO clock reads at most.
#pragma once

#include <cstdint>

#include "insd/records.hpp"
#include "insd/time.hpp"

namespace insd::core {

class UtcMapping {
 public:
  void observe(const GnssFix& fix) {
    if (fix.utc_ns == 0 || (fix.flags & kGnssHasUtcDate) == 0) return;
    const std::int64_t epoch_ns = fix.t_ns - (fix.latency_ns > 0 ? fix.latency_ns : 0);
    utc_minus_mono_ns_ = fix.utc_ns - epoch_ns;
    from_gnss_ = true;
  }

  // nav.utc_ns for nav.t_ns, and kNavUtcFromGnss saying where it came from. wall_clock: fall
  // back to CLOCK_REALTIME before the first dated fix (real time only).
  void stamp(NavState& nav, bool wall_clock) const {
    nav.validity &= ~static_cast<std::uint32_t>(kNavUtcFromGnss);
    if (from_gnss_) {
      nav.utc_ns = nav.t_ns + utc_minus_mono_ns_;
      nav.validity |= kNavUtcFromGnss;
    } else if (wall_clock) {
      nav.utc_ns = nav.t_ns + (realtime_ns() - monotonic_ns());
    } else {
      nav.utc_ns = 0;
    }
  }

  bool from_gnss() const { return from_gnss_; }

 private:
  std::int64_t utc_minus_mono_ns_ = 0;  // UTC - CLOCK_MONOTONIC at the latest dated fix's epoch
  bool from_gnss_ = false;
};

}  // namespace insd::core
