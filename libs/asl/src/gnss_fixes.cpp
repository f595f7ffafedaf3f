#include "insd/asl/gnss_fixes.hpp"

#include <algorithm>
#include <limits>

#include "insd/asl/nmea_log.hpp"
#include "insd/nmea/fix_assembler.hpp"

namespace insd::asl {

std::vector<GnssFix> read_gnss_fixes(const std::filesystem::path& folder, std::uint16_t source_id,
                                     GnssFixReadStats* stats) {
  ReadStats st;
  const std::vector<NmeaLine> lines = read_nmea_log(folder, &st);
  nmea::FixAssembler::Options opt;
  opt.source_id = source_id;
  nmea::FixAssembler assembler(opt);
  // The serial port's framing rule, a line at a time: " $GPRMC..." is decoded, its space counted.
  nmea::LineFramer framer(opt.max_len);
  std::vector<GnssFix> fixes;
  for (const NmeaLine& l : lines) {
    if (auto f = assembler.poll(l.t_ns)) fixes.push_back(*f);
    framer.push_line(l.sentence, l.t_ns, [&](std::string_view sentence, std::int64_t t_ns) {
      if (auto f = assembler.feed(sentence, t_ns)) fixes.push_back(*f);
    });
  }
  if (auto f = assembler.poll(std::numeric_limits<std::int64_t>::max(), true)) fixes.push_back(*f);
  if (stats != nullptr) {
    stats->framing = framer.counters();
    stats->malformed = st.skipped_time + stats->framing.malformed() + assembler.counters().malformed();
  }
  // Fixes come out in epoch order already; a sort keeps the merge correct if a receiver's epochs
  // ever overlap.
  std::stable_sort(fixes.begin(), fixes.end(), [](const GnssFix& a, const GnssFix& b) { return a.t_ns < b.t_ns; });
  return fixes;
}

}  // namespace insd::asl
