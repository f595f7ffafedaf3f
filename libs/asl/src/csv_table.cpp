#include "insd/asl/csv_table.hpp"

#include <charconv>
#include <cstdint>
#include <cmath>
#include <fstream>
#include <limits>

namespace insd::asl {

void throw_data_error(const std::filesystem::path& file, std::uint64_t line, std::string_view what) {
  std::string msg = file.string();
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  msg += what;
  throw DataError(msg);
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits on ',' into `out` (views into `line`).
void split_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool parse_double(std::string_view s, double& out) {
  if (s.empty()) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (s.front() == '+') s.remove_prefix(1);
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    // The recorder's flag columns (health, validity) are hex integers.
    std::uint64_t bits = 0;
    const auto [end, ec] = std::from_chars(s.data() + 2, s.data() + s.size(), bits, 16);
    out = static_cast<double>(bits);
    return ec == std::errc{} && end == s.data() + s.size() && bits <= (std::uint64_t{1} << 53);
  }
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && end == s.data() + s.size();
}

}  // namespace

std::string_view column_name(std::string_view field) {
  field = trim(field);
  if (!field.empty() && field.front() == '#') field.remove_prefix(1);
  const std::size_t bracket = field.find('[');
  if (bracket != std::string_view::npos) field = field.substr(0, bracket);
  return trim(field);
}

CsvTable read_csv(const std::filesystem::path& file, std::span<const ColumnRequest> columns, ReadLimit limit) {
  std::ifstream in(file);
  if (!in) throw_data_error(file, 0, "cannot open (missing or unreadable)");
  return read_csv(in, file, columns, limit);
}

CsvTable read_csv(std::istream& in, const std::filesystem::path& file,
                  std::span<const ColumnRequest> columns, ReadLimit limit) {
  std::string line;
  std::uint64_t line_no = 0;
  std::vector<std::string_view> fields;
  // Header: the first non-empty line.
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw_data_error(file, 0, "empty file (no header line)");
  const std::string header = line;
  split_fields(header, fields);

  auto find_column = [&](std::string_view name) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (column_name(fields[i]) == name) return static_cast<std::ptrdiff_t>(i);
    }
    return -1;
  };
  const std::ptrdiff_t t_col = find_column("timestamp");
  if (t_col < 0) throw_data_error(file, line_no, "header has no 'timestamp' column");

  CsvTable table;
  std::vector<std::ptrdiff_t> index;
  for (const ColumnRequest& c : columns) {
    const std::ptrdiff_t i = find_column(c.name);
    if (i < 0 && c.required) {
      throw_data_error(file, line_no, "header has no '" + std::string(c.name) + "' column");
    }
    index.push_back(i);
    table.present_.push_back(i >= 0);
  }
  const std::size_t n_header = fields.size();

  std::int64_t last_t = std::numeric_limits<std::int64_t>::min();
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view view = trim(line);
    if (view.empty() || view.front() == '#') continue;
    split_fields(view, fields);
    if (fields.size() < n_header) {
      throw_data_error(file, line_no, "expected " + std::to_string(n_header) + " fields, found " +
                                          std::to_string(fields.size()));
    }
    // Timestamp: an integer; NaN (or a float that is not finite) marks a lost sample.
    const std::string_view ts = fields[static_cast<std::size_t>(t_col)];
    std::int64_t t = 0;
    const auto [end, ec] = std::from_chars(ts.data(), ts.data() + ts.size(), t);
    if (ec != std::errc{} || end != ts.data() + ts.size()) {
      double as_double = 0.0;
      if (!parse_double(ts, as_double)) {
        throw_data_error(file, line_no, "timestamp '" + std::string(ts) + "' is not a number");
      }
      ++table.stats_.skipped_time;  // NaN/inf or fractional: not a usable time
      continue;
    }
    if (t <= last_t) {
      ++table.stats_.skipped_time;
      continue;
    }
    if (limit.from_first) {
      // Saturating: a limit near the int64 maximum means "no limit".
      limit.until_ns = t > std::numeric_limits<std::int64_t>::max() - limit.until_ns ? std::numeric_limits<std::int64_t>::max()
                                                                                     : t + limit.until_ns;
      limit.from_first = false;
    }
    if (t > limit.until_ns) break;
    const std::size_t base = table.values_.size();
    table.values_.resize(base + index.size());
    for (std::size_t c = 0; c < index.size(); ++c) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (index[c] >= 0) {
        const std::string_view f = fields[static_cast<std::size_t>(index[c])];
        if (!parse_double(f, v)) {
          throw_data_error(file, line_no, "column '" + std::string(columns[c].name) + "': '" +
                                              std::string(f) + "' is not a number");
        }
      }
      table.values_[base + c] = v;
    }
    table.t_ns_.push_back(t);
    last_t = t;
  }
  if (in.bad()) throw_data_error(file, line_no, "read error");
  table.stats_.rows = table.t_ns_.size();
  return table;
}

}  // namespace insd::asl
