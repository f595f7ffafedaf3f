// libFuzzer entry for gnss0/nmea.log, the way the replay plugin reads it: the log reader splits
// "timestamp_ns,<sentence>" lines, then every sentence is framed (LineFramer::push_line, the
// serial port's rule) and goes through the fix assembler with its timestamp, polled before each line and forced at the end of the data (plugins/replay
// assemble_fixes). Bad lines must come out as DataError or counted drops, never as a crash, a
// sanitizer report or a fix out of time order.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "insd/asl/nmea_log.hpp"
#include "insd/nmea/fix_assembler.hpp"
#include "insd/nmea/line_framer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<insd::asl::NmeaLine> lines;
  insd::asl::ReadStats stats;
  try {
    lines = insd::asl::read_nmea_log(in, "fuzz/gnss0/nmea.log", &stats);
  } catch (const insd::asl::DataError&) {
    return 0;  // a clear error naming the line: the expected outcome for most inputs
  }
  if (stats.rows != lines.size()) std::abort();
  std::int64_t last_line_t = std::numeric_limits<std::int64_t>::min();
  for (const auto& l : lines) {
    if (l.t_ns < last_line_t) std::abort();  // the reader drops lines that go back in time
    last_line_t = l.t_ns;
  }

  insd::nmea::FixAssembler assembler;
  insd::nmea::LineFramer framer;
  std::int64_t last_fix_t = std::numeric_limits<std::int64_t>::min();
  auto check = [&](const std::optional<insd::GnssFix>& f) {
    if (!f) return;
    if (f->t_ns < last_fix_t) std::abort();  // fixes leave in epoch order
    last_fix_t = f->t_ns;
  };
  for (const auto& l : lines) {
    check(assembler.poll(l.t_ns));
    framer.push_line(l.sentence, l.t_ns, [&](std::string_view sentence, std::int64_t t_ns) {
      if (sentence.size() > framer.max_len() || (sentence[0] != '$' && sentence[0] != '!')) std::abort();
      check(assembler.feed(sentence, t_ns));
    });
  }
  check(assembler.poll(std::numeric_limits<std::int64_t>::max(), true));
  return 0;
}
