// The GPS fix's way to the estimator when `gps_via_nmea` is set: formatted as GGA + RMC and
// decoded by insd's real NMEA parser, so what reaches the estimator is what a receiver's text
// gives. Private to the sim plugin; both vehicles use it.
#pragma once

#include <cstdint>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/records.hpp"
#include "insd/sim/nmea_writer.hpp"

namespace insd::sim {

class NmeaRoundTrip {
 public:
  explicit NmeaRoundTrip(std::uint16_t source_id);
  // Replaces `fix` by its decoded self; false when our own sentences were refused (a bug: the
  // caller counts it as malformed and pushes nothing).
  bool pass(GnssFix& fix, double geoid_separation_m, std::int64_t t_ns);

 private:
  nmea::FixAssembler assembler_;
  char sentence_[kNmeaMaxLen];
};

}  // namespace insd::sim
