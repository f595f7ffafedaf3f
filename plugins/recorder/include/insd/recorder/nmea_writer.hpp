// Regenerates NMEA-0183 GGA + RMC (+ PUBX,00) sentences (with checksums) from a GnssFix, so a recorded run's
// gnss0/nmea.log goes back through the same parser as a receiver's output when it is replayed.
//
// Precision: latitude/longitude minutes with 7 decimals (~0.2 mm), altitude, speed and course in
// shortest round-trip form. Time of day from utc_ns; a fix without UTC (utc_ns = 0) takes its
// monotonic time of day instead, so its epochs stay distinct for the assembler. The date goes into
// RMC only when the fix has one (kGnssHasUtcDate).
#pragma once

#include <string>
#include <string_view>

#include "insd/records.hpp"

namespace insd::recorder {

// "$<body>*hh" for a body without '$' and '*'.
std::string with_checksum(std::string_view body);

std::string gga_sentence(const GnssFix& fix);
std::string rmc_sentence(const GnssFix& fix);
// u-blox PUBX,00, written beside GGA + RMC only for a fix with a vertical velocity
// (kGnssHasVerticalVelocity), the one thing those two cannot carry. Accuracy fields stay empty.
std::string pubx_position_sentence(const GnssFix& fix);

}  // namespace insd::recorder
