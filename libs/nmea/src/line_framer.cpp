#include "insd/nmea/line_framer.hpp"

#include <sstream>

namespace insd::nmea {

std::string describe(const FramerCounters& c) {
  std::ostringstream s;
  s << c.lines << " sentences, " << c.garbage_bytes << " byte(s) skipped before a start character ("
    << c.garbage_runs << " run(s)), " << c.too_long << " too long, " << c.interrupted << " interrupted, "
    << c.bad_bytes << " with a bad byte";
  return s.str();
}

}  // namespace insd::nmea
