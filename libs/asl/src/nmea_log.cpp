#include "insd/asl/nmea_log.hpp"

#include <charconv>
#include <fstream>
#include <istream>
#include <limits>

namespace insd::asl {

std::optional<NmeaLineView> split_nmea_log_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
  const std::size_t comma = line.find(',');
  if (comma == std::string_view::npos || comma == 0) return std::nullopt;
  NmeaLineView out;
  const auto [end, ec] = std::from_chars(line.data(), line.data() + comma, out.t_ns);
  if (ec != std::errc{} || end != line.data() + comma) return std::nullopt;
  out.sentence = line.substr(comma + 1);
  return out;
}

std::filesystem::path nmea_log_file(const std::filesystem::path& folder) {
  return folder / "gnss0" / "nmea.log";
}

std::vector<NmeaLine> read_nmea_log(const std::filesystem::path& folder, ReadStats* stats) {
  const std::filesystem::path file = nmea_log_file(folder);
  std::ifstream in(file);
  if (!in) throw_data_error(file, 0, "cannot open (missing or unreadable)");
  return read_nmea_log(in, file, stats);
}

std::vector<NmeaLine> read_nmea_log(std::istream& in, const std::filesystem::path& file,
                                    ReadStats* stats) {
  std::vector<NmeaLine> out;
  ReadStats st;
  std::string line;
  std::uint64_t line_no = 0;
  std::int64_t last_t = std::numeric_limits<std::int64_t>::min();
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r" || line.front() == '#') continue;
    const std::optional<NmeaLineView> v = split_nmea_log_line(line);
    if (!v) throw_data_error(file, line_no, "expected 'timestamp_ns,<NMEA sentence>'");
    if (v->t_ns < last_t) {
      ++st.skipped_time;
      continue;
    }
    last_t = v->t_ns;
    out.push_back(NmeaLine{v->t_ns, std::string(v->sentence)});
  }
  st.rows = out.size();
  if (stats != nullptr) *stats = st;
  return out;
}

}  // namespace insd::asl
