// insd-nmea FILE|-: decode an NMEA capture and print one gpsd-style TPV JSON object per fix, then
// a summary of what was rejected and why.
//
// Input lines are either plain sentences or `timestamp_ns,sentence` (the nav data sets'
// gnss0/nmea.log). With timestamps, epochs also close on the assembler's timeout; plain lines
// carry no timing, so their epochs close only when a new time arrives (and at the end). Each
// sentence is framed as the serial port frames it (nmea::LineFramer): bytes before its '$' are
// skipped and counted ("framing" in the summary), as gpsd skips them.
//
//   insd-nmea /work/shared/data/nmea/gpsd/mtk-3329.log
//   insd-nmea --no-checksum - < capture.txt
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/nmea/line_framer.hpp"
#include "tpv_json.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: insd-nmea [--no-checksum] FILE|-\n"
               "  decodes NMEA-0183 (plain lines or timestamp_ns,sentence) into gpsd TPV JSON lines\n");
  return 2;
}

// "123,$GPGGA..." -> 123 and the sentence; anything else is a plain sentence.
bool split_timestamp(std::string_view line, std::int64_t& t_ns, std::string_view& sentence) {
  const auto comma = line.find(',');
  if (comma == 0 || comma == std::string_view::npos || comma > 19) return false;
  std::int64_t t = 0;
  for (char c : line.substr(0, comma)) {
    if (c < '0' || c > '9') return false;
    t = t * 10 + (c - '0');
  }
  t_ns = t;
  sentence = line.substr(comma + 1);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  insd::nmea::FixAssembler::Options options;
  const char* path = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-checksum") == 0) {
      options.require_checksum = false;
    } else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      return usage();
    } else if (path == nullptr) {
      path = argv[i];
    } else {
      return usage();
    }
  }
  if (path == nullptr) return usage();
  std::ifstream file;
  if (std::strcmp(path, "-") != 0) {
    file.open(path);
    if (!file) {
      std::fprintf(stderr, "insd-nmea: cannot open %s: %s\n", path, std::strerror(errno));
      return 1;
    }
  }
  std::istream& in = std::strcmp(path, "-") == 0 ? std::cin : file;

  insd::nmea::FixAssembler assembler(options);
  insd::nmea::LineFramer framer(options.max_len);
  std::uint64_t fixes = 0;
  auto emit = [&](const std::optional<insd::GnssFix>& f) {
    if (!f) return;
    ++fixes;
    std::cout << insd::nmea::tpv_json(*f) << '\n';
  };
  std::int64_t last_t = 0;
  for (std::string line; std::getline(in, line);) {
    std::string_view text(line);
    while (!text.empty() && (text.back() == '\r' || text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    if (text.empty() || text.front() == '#') continue;  // comments, as in gpsd's captures
    std::int64_t t = last_t;
    std::string_view sentence = text;
    if (split_timestamp(text, t, sentence)) {
      emit(assembler.poll(t));
      last_t = t;
    }
    framer.push_line(sentence, t, [&](std::string_view framed, std::int64_t t_first) {
      emit(assembler.feed(framed, t_first));
    });
  }
  emit(assembler.poll(last_t, true));

  const auto& c = assembler.counters();
  std::cout << "{\"class\":\"SUMMARY\",\"fixes\":" << fixes << ",\"accepted\":" << c.accepted
            << ",\"late\":" << c.late << ",\"rejected\":{";
  bool first = true;
  for (std::size_t r = 1; r < insd::nmea::kRejectReasons; ++r) {
    std::cout << (first ? "" : ",") << '"' << insd::nmea::to_string(static_cast<insd::nmea::Reject>(r))
              << "\":" << c.rejected[r];
    first = false;
  }
  const auto& f = framer.counters();
  std::cout << "},\"framing\":{\"skipped_bytes\":" << f.garbage_bytes << ",\"skipped_runs\":" << f.garbage_runs
            << ",\"too_long\":" << f.too_long << ",\"interrupted\":" << f.interrupted
            << ",\"bad_bytes\":" << f.bad_bytes << "}}\n";
  return 0;
}
