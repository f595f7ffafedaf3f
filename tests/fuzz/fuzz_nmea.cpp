// libFuzzer entry for the NMEA framer and parser: arbitrary bytes go through everything a
// receiver's bytes go through (LineFramer -> FixAssembler, MTK acknowledgement parsing), and
// through the text-line parser in both modes. Any crash, sanitizer report or broken invariant
// (below) is a bug. Built by tests/fuzz/CMakeLists.txt (libFuzzer with clang, else a corpus driver).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/nmea/line_framer.hpp"
#include "insd/nmea/messages.hpp"
#include "insd/nmea/mtk.hpp"

namespace {

void check_fix(const insd::GnssFix& f) {
  // A fix either has a position inside WGS-84 bounds or says it has none.
  if (f.fix_type == insd::FixType::kNone) {
    if (!std::isnan(f.lat_deg)) std::abort();
    return;
  }
  if (!(std::fabs(f.lat_deg) <= 90.0) || !(std::fabs(f.lon_deg) <= 180.0)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::uint8_t knobs = size > 0 ? data[0] : 0;

  insd::nmea::FixAssembler::Options o;
  o.require_checksum = (knobs & 1) != 0;
  o.epoch_timeout_ns = (knobs & 2) ? 1 : 150'000'000;
  insd::nmea::FixAssembler assembler(o);
  insd::nmea::LineFramer framer((knobs & 4) ? 24 : insd::nmea::LineFramer::kDefaultMaxLen);
  std::int64_t t = 0;
  // Split the input in two reads to exercise partial lines.
  const std::size_t cut = size / 2;
  for (std::string_view part : {bytes.substr(0, cut), bytes.substr(cut)}) {
    framer.push(part, t, [&](std::string_view line, std::int64_t t_first) {
      if (auto f = assembler.feed(line, t_first)) check_fix(*f);
      (void)insd::nmea::parse_mtk_ack(line);
      if (line.size() > framer.max_len()) std::abort();
    });
    t += 100'000'000;
    if (auto f = assembler.poll(t)) check_fix(*f);
  }
  if (auto f = assembler.poll(t, true)) check_fix(*f);

  insd::nmea::Message m;
  (void)insd::nmea::parse_message(bytes, insd::nmea::ParseOptions{false, true, 0}, m);
  (void)insd::nmea::parse_message(bytes, insd::nmea::ParseOptions{true, false, 82}, m);
  return 0;
}
