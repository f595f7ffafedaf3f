#include "gnss_emitter.hpp"

#include <optional>
#include <string_view>

namespace insd::sim {

namespace {

nmea::FixAssembler::Options options_for(std::uint16_t source_id) {
  nmea::FixAssembler::Options o;
  o.source_id = source_id;
  o.rollover_pivot_utc_ns = 0;  // simulated dates are real dates: never roll them over
  return o;
}

}  // namespace

NmeaRoundTrip::NmeaRoundTrip(std::uint16_t source_id) : assembler_(options_for(source_id)), sentence_{} {}

bool NmeaRoundTrip::pass(GnssFix& f, double geoid_separation_m, std::int64_t t_ns) {
  const NmeaEpoch epoch{f.utc_ns, f.lat_deg, f.lon_deg, f.alt_msl_m, geoid_separation_m,
                        f.speed_m_s, f.course_deg, f.hdop, f.satellites};
  std::optional<GnssFix> decoded;
  for (auto* format : {&format_gga, &format_rmc}) {
    const std::size_t n = format(epoch, sentence_);
    if (auto out = assembler_.feed(std::string_view(sentence_, n), t_ns)) decoded = out;
  }
  if (auto out = assembler_.poll(t_ns, true)) decoded = out;  // the epoch is complete
  if (!decoded) return false;
  f = *decoded;
  return true;
}

}  // namespace insd::sim
