#include "insd/sim/utc.hpp"

#include <charconv>
#include <chrono>

namespace insd::sim {

namespace {

bool read_int(std::string_view text, std::size_t pos, std::size_t len, int& out) {
  if (pos + len > text.size()) return false;
  const char* first = text.data() + pos;
  const auto r = std::from_chars(first, first + len, out);
  return r.ec == std::errc{} && r.ptr == first + len;
}

}  // namespace

std::optional<std::int64_t> parse_utc_ns(std::string_view t) {
  int y, mo, d, h, mi, s;
  if (t.size() < 19 || t[4] != '-' || t[7] != '-' || (t[10] != 'T' && t[10] != ' ') ||
      t[13] != ':' || t[16] != ':') {
    return std::nullopt;
  }
  if (!read_int(t, 0, 4, y) || !read_int(t, 5, 2, mo) || !read_int(t, 8, 2, d) ||
      !read_int(t, 11, 2, h) || !read_int(t, 14, 2, mi) || !read_int(t, 17, 2, s)) {
    return std::nullopt;
  }
  std::size_t pos = 19;
  std::int64_t frac_ns = 0;
  if (pos < t.size() && t[pos] == '.') {
    std::int64_t scale = 100'000'000;
    for (++pos; pos < t.size() && t[pos] >= '0' && t[pos] <= '9'; ++pos) {
      frac_ns += (t[pos] - '0') * scale;
      scale /= 10;
    }
  }
  if (pos < t.size() && t[pos] == 'Z') ++pos;
  if (pos != t.size()) return std::nullopt;
  using namespace std::chrono;
  const year_month_day ymd{year{y}, month{static_cast<unsigned>(mo)}, day{static_cast<unsigned>(d)}};
  if (!ymd.ok() || h > 23 || mi > 59 || s > 60) return std::nullopt;
  const auto days = sys_days{ymd}.time_since_epoch();
  const std::int64_t secs = duration_cast<seconds>(days).count() + h * 3600LL + mi * 60LL + s;
  return secs * 1'000'000'000LL + frac_ns;
}

}  // namespace insd::sim
