#include "insd/nmea/fields.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace insd::nmea {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxMagnitude = 2147483647.0;

bool is_digit(char c) { return c >= '0' && c <= '9'; }

int two_digits(std::string_view s, std::size_t at) { return (s[at] - '0') * 10 + (s[at + 1] - '0'); }

bool all_digits(std::string_view s) {
  for (char c : s) {
    if (!is_digit(c)) return false;
  }
  return true;
}

// Validates [spaces][sign]digits[.digits] and returns the part std::from_chars can read.
bool number_text(std::string_view f, bool allow_fraction, std::string_view& text, bool& negative) {
  while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
  negative = false;
  if (!f.empty() && (f.front() == '+' || f.front() == '-')) {
    negative = f.front() == '-';
    f.remove_prefix(1);
  }
  std::size_t digits = 0;
  bool dot = false;
  for (char c : f) {
    if (is_digit(c)) {
      ++digits;
    } else if (c == '.' && allow_fraction && !dot) {
      dot = true;
    } else {
      return false;
    }
  }
  if (digits == 0) return false;
  text = f;
  return true;
}

}  // namespace

std::int64_t TimeOfDay::ns_of_day() const {
  return ((static_cast<std::int64_t>(hour) * 60 + minute) * 60 + second) * kNsPerSecond + nanosecond;
}

bool parse_decimal(std::string_view field, double& out) {
  if (field.empty()) {
    out = kNaN;
    return true;
  }
  std::string_view text;
  bool negative = false;
  if (!number_text(field, true, text, negative)) return false;
  double v = 0.0;
  // from_chars follows strtod's grammar, so "5." and ".5" read as NMEA writes them.
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) return false;
  if (v > kMaxMagnitude) return false;
  out = negative ? -v : v;
  return true;
}

bool parse_integer(std::string_view field, std::optional<std::int64_t>& out) {
  if (field.empty()) {
    out.reset();
    return true;
  }
  std::string_view text;
  bool negative = false;
  if (!number_text(field, false, text, negative)) return false;
  std::int64_t v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) return false;
  if (static_cast<double>(v) > kMaxMagnitude) return false;
  out = negative ? -v : v;
  return true;
}

bool parse_time(std::string_view f, std::optional<TimeOfDay>& out) {
  if (f.empty()) {
    out.reset();
    return true;
  }
  if (f.size() < 6 || !all_digits(f.substr(0, 6))) return false;
  TimeOfDay t;
  t.hour = two_digits(f, 0);
  t.minute = two_digits(f, 2);
  t.second = two_digits(f, 4);
  if (t.hour > 23 || t.minute > 59 || t.second > 60) return false;
  if (f.size() > 6) {
    std::string_view frac = f.substr(7);
    if (f[6] != '.' || frac.empty() || !all_digits(frac)) return false;
    // Receivers give 1..3 decimals; digits beyond nanoseconds carry nothing and are dropped.
    std::int32_t ns = 0;
    for (std::size_t i = 0; i < 9; ++i) ns = ns * 10 + (i < frac.size() ? frac[i] - '0' : 0);
    t.nanosecond = ns;
  }
  out = t;
  return true;
}

bool parse_date(std::string_view f, std::optional<Date>& out) {
  if (f.empty()) {
    out.reset();
    return true;
  }
  if (f.size() != 6 || !all_digits(f)) return false;
  Date d{two_digits(f, 0), two_digits(f, 2), two_digits(f, 4)};
  if (d.day < 1 || d.day > 31 || d.month < 1 || d.month > 12) return false;
  out = d;
  return true;
}

bool parse_hemisphere(std::string_view f, int& sign) {
  if (f.empty()) {
    sign = 0;
    return true;
  }
  if (f.size() != 1) return false;
  switch (f[0]) {
    case 'N': case 'E': sign = 1; return true;
    case 'S': case 'W': sign = -1; return true;
    default: return false;
  }
}

bool parse_char(std::string_view f, std::string_view allowed, char& out) {
  if (f.empty()) {
    out = '\0';
    return true;
  }
  if (f.size() != 1 || allowed.find(f[0]) == std::string_view::npos) return false;
  out = f[0];
  return true;
}

bool parse_coordinate(std::string_view value, std::string_view hemisphere, bool latitude, double& deg) {
  double ddmm = kNaN;
  int sign = 0;
  if (!parse_decimal(value, ddmm) || !parse_hemisphere(hemisphere, sign)) return false;
  if (std::isnan(ddmm) && sign == 0) {
    deg = kNaN;
    return true;
  }
  if (std::isnan(ddmm) || sign == 0 || ddmm < 0.0) return false;
  const char h = hemisphere[0];
  if (latitude != (h == 'N' || h == 'S')) return false;
  double d = ddmm_to_degrees(ddmm);
  if (d > (latitude ? 90.0 : 180.0)) return false;
  deg = sign * d;
  return true;
}

double ddmm_to_degrees(double ddmm) {
  if (std::isnan(ddmm)) return ddmm;
  double whole_deg = std::trunc(ddmm / 100.0);
  return whole_deg + (ddmm - whole_deg * 100.0) / 60.0;
}

int full_year(int y) {
  if (y >= 100) return y;
  return y < 80 ? 2000 + y : 1900 + y;
}

std::int64_t days_from_civil(int year, int month, int day) {
  // Howard Hinnant, "chrono-Compatible Low-Level Date Algorithms".
  const std::int64_t y = static_cast<std::int64_t>(year) - (month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t mp = (month + 9) % 12;
  const std::int64_t doy = (153 * mp + 2) / 5 + day - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

CivilDate civil_from_days(std::int64_t days) {
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  CivilDate date;
  date.day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  date.month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  date.year = static_cast<int>(yoe + era * 400 + (date.month <= 2 ? 1 : 0));
  return date;
}

std::int64_t utc_ns(const Date& date, const TimeOfDay& time) {
  return days_from_civil(full_year(date.year), date.month, date.day) * kNsPerDay + time.ns_of_day();
}

std::int64_t correct_week_rollover(std::int64_t t_ns, std::int64_t pivot_ns) {
  if (pivot_ns <= 0) return t_ns;
  // Bounded: dates before 1970 cannot be written in NMEA's two-digit years anyway.
  for (int i = 0; i < 8 && t_ns < pivot_ns; ++i) t_ns += kWeekRolloverNs;
  return t_ns;
}

}  // namespace insd::nmea
