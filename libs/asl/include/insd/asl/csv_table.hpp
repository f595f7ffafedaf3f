// A reader for ASL/EuRoC CSV files that finds its columns by header name.
//
// The header is the first line, "#timestamp [ns],w_RS_S_x [rad s^-1],...": a column's name is the
// field without the leading '#' and without the bracketed unit. Columns are looked up by name, so
// extra columns and any order are accepted. Values go through std::from_chars ("nan" is a value,
// an empty field is NaN: the recorder leaves unknown values empty; "0x.." is a hex integer, the
// recorder's flag columns). A row that is not numbers, or has fewer fields than the header, is an
// error naming the file and line; a row whose timestamp is
// NaN or not after the previous row's is counted in ReadStats and skipped, so one glitch in a
// recording does not throw the rest away.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "insd/asl/data_error.hpp"

namespace insd::asl {

struct ColumnRequest {
  std::string_view name;  // header name without unit, e.g. "w_RS_S_x"
  bool required = true;   // a missing required column is an error naming the file
};

// Where to stop reading a time-ordered file early (a replay's stop_s on a long recording): rows
// after `until_ns` are not read. With from_first, until_ns counts from the file's first timestamp.
struct ReadLimit {
  std::int64_t until_ns = std::numeric_limits<std::int64_t>::max();
  bool from_first = false;
};

// Row-major table of the requested columns (same order as requested), one timestamp per row.
class CsvTable {
 public:
  std::size_t rows() const { return t_ns_.size(); }
  std::size_t columns() const { return present_.size(); }
  std::int64_t t_ns(std::size_t row) const { return t_ns_[row]; }
  double at(std::size_t row, std::size_t col) const { return values_[row * present_.size() + col]; }
  // False for an optional column the file does not have (its values are NaN).
  bool has(std::size_t col) const { return present_[col]; }
  const ReadStats& stats() const { return stats_; }

 private:
  friend CsvTable read_csv(std::istream&, const std::filesystem::path&, std::span<const ColumnRequest>,
                           ReadLimit);
  std::vector<std::int64_t> t_ns_;
  std::vector<double> values_;
  std::vector<bool> present_;
  ReadStats stats_;
};

// Reads `file`; the timestamp column ("timestamp") is always read. Throws DataError.
CsvTable read_csv(const std::filesystem::path& file, std::span<const ColumnRequest> columns, ReadLimit limit = {});
// The same from an open stream; `file` only names it in errors (the fuzz target reads memory).
CsvTable read_csv(std::istream& in, const std::filesystem::path& file,
                  std::span<const ColumnRequest> columns, ReadLimit limit = {});

// The name part of a header field: "#timestamp [ns]" -> "timestamp", " q_RS_w []" -> "q_RS_w".
std::string_view column_name(std::string_view header_field);

}  // namespace insd::asl
