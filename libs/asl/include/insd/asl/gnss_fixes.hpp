// gnss0/nmea.log decoded into fixes, as a serial receiver's bytes would be: insd_nmea's LineFramer
// (bytes before a sentence's '$' skipped and counted) and FixAssembler. Each fix keeps the
// reception time of its epoch's first sentence. One reader for the replay source (which feeds the
// fixes to the estimators) and insd-eval (which scores the raw GPS and finds its gaps).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "insd/nmea/line_framer.hpp"
#include "insd/records.hpp"

namespace insd::asl {

struct GnssFixReadStats {
  std::uint64_t malformed = 0;         // lines with a bad time prefix order, bad frames, bad sentences
  nmea::FramerCounters framing{};
};

// Fixes of <folder>/gnss0/nmea.log in time order; throws DataError (a line without a time prefix).
std::vector<GnssFix> read_gnss_fixes(const std::filesystem::path& folder, std::uint16_t source_id = 0,
                                     GnssFixReadStats* stats = nullptr);

}  // namespace insd::asl
