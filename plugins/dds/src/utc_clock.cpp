#include "insd/dds/utc_clock.hpp"

namespace insd::dds {

void UtcClock::refresh_realtime() {
  const std::int64_t mono_before = monotonic_now_ns();
  const std::int64_t real = realtime_now_ns();
  const std::int64_t mono_after = monotonic_now_ns();
  // Midpoint of the two monotonic reads: halves the error of a preemption between the calls.
  realtime_offset_ns_ = real - (mono_before + (mono_after - mono_before) / 2);
  realtime_known_ = true;
}

void UtcClock::observe(const NavState& nav) {
  if (nav.utc_ns == 0) return;
  estimate_offset_ns_ = nav.utc_ns - nav.t_ns;
  estimate_source_ = (nav.validity & kNavUtcFromGnss) != 0 ? UtcSource::kGnss : UtcSource::kRealtime;
}

Utc UtcClock::at(std::int64_t t_mono_ns) const {
  if (estimate_source_ != UtcSource::kUnknown) return {t_mono_ns + estimate_offset_ns_, estimate_source_};
  if (realtime_known_) return {t_mono_ns + realtime_offset_ns_, UtcSource::kRealtime};
  return {};
}

}  // namespace insd::dds
