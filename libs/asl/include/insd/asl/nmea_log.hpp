// gnss0/nmea.log: one NMEA sentence per line, prefixed with the time it was received,
// "timestamp_ns,$GPGGA,...*hh". Only the prefix is checked here; the sentence itself goes through
// the NMEA parser (libs/nmea), which counts and drops bad sentences.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "insd/asl/data_error.hpp"

namespace insd::asl {

struct NmeaLine {
  std::int64_t t_ns = 0;
  std::string sentence;  // without line ending
};

struct NmeaLineView {
  std::int64_t t_ns = 0;
  std::string_view sentence;
};

// Splits one line; nullopt when it has no "<integer>," prefix.
std::optional<NmeaLineView> split_nmea_log_line(std::string_view line);

// Reads <folder>/gnss0/nmea.log. A line without a timestamp prefix is an error naming file and
// line; a timestamp earlier than the previous line's is counted and skipped (several sentences of
// one epoch share a timestamp, so equal is fine).
std::filesystem::path nmea_log_file(const std::filesystem::path& folder);
std::vector<NmeaLine> read_nmea_log(const std::filesystem::path& folder, ReadStats* stats = nullptr);
// The same from an open stream; `file` only names it in errors.
std::vector<NmeaLine> read_nmea_log(std::istream& in, const std::filesystem::path& file,
                                    ReadStats* stats = nullptr);

}  // namespace insd::asl
