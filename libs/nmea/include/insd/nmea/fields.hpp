// Field scanners and UTC arithmetic shared by the sentence parsers.
//
// Every scanner returns false when the field is malformed and then leaves its output untouched;
// an empty field is valid and reads as "absent" (NaN, std::nullopt, 0). Grammar of numbers, as in
// minmea: leading spaces allowed, optional sign, digits with an optional fraction, nothing after.
// Magnitudes above 2^31-1 are rejected: no NMEA-0183 quantity comes near, so such a field is
// corrupt (the same bound as minmea's fixed-point scanner).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace insd::nmea {

struct TimeOfDay {
  int hour = 0;
  int minute = 0;
  int second = 0;  // 0..60: 60 is a leap second
  std::int32_t nanosecond = 0;
  // Nanoseconds since 00:00:00 of the day (a leap second gives 86400 s + fraction).
  std::int64_t ns_of_day() const;
};

struct Date {
  int day = 0;
  int month = 0;
  int year = 0;  // as written: two digits in RMC (99), four in ZDA (2004)
};

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;
inline constexpr std::int64_t kNsPerDay = 86'400 * kNsPerSecond;

bool parse_decimal(std::string_view field, double& out);                  // NaN when empty
bool parse_integer(std::string_view field, std::optional<std::int64_t>& out);
bool parse_time(std::string_view field, std::optional<TimeOfDay>& out);   // hhmmss[.f...]
bool parse_date(std::string_view field, std::optional<Date>& out);        // ddmmyy
// 'N' or 'E' -> +1, 'S' or 'W' -> -1, empty -> 0.
bool parse_hemisphere(std::string_view field, int& sign);
// One character from `allowed`, or empty ('\0').
bool parse_char(std::string_view field, std::string_view allowed, char& out);
// ddmm.mmmm (latitude) / dddmm.mmmm (longitude) plus its hemisphere letter, to signed degrees.
// Both empty -> NaN. One without the other, the wrong hemisphere letter or |lat| > 90, |lon| > 180
// is malformed.
bool parse_coordinate(std::string_view value, std::string_view hemisphere, bool latitude, double& deg);

// ddmm.mmmm to degrees (minmea_tocoord); NaN stays NaN.
double ddmm_to_degrees(double ddmm);

// Two-digit years: 80..99 are 19yy, 00..79 are 20yy (the minmea/gpsd convention); four-digit
// years are taken as written.
int full_year(int year_as_written);
// Days since 1970-01-01 of a proleptic Gregorian date (Howard Hinnant's days_from_civil).
std::int64_t days_from_civil(int year, int month, int day);
// The inverse: the date `days` after 1970-01-01 (Howard Hinnant's civil_from_days).
struct CivilDate {
  int year = 1970, month = 1, day = 1;
};
CivilDate civil_from_days(std::int64_t days);
// UTC nanoseconds since the Unix epoch of a date (year as written) and a time of day.
std::int64_t utc_ns(const Date& date, const TimeOfDay& time);

// GPS week-number rollover: receivers with a 10-bit week counter report dates 1024 weeks (7168
// days) early once their firmware's epoch has passed (gpsd's april6_2019 capture: "220899" on
// 2019-04-07). Any UTC before `pivot_ns` is moved forward by 1024 weeks until it is not;
// pivot_ns <= 0 disables the correction.
std::int64_t correct_week_rollover(std::int64_t utc_ns, std::int64_t pivot_ns);
inline constexpr std::int64_t kWeekRolloverNs = 1024LL * 7 * kNsPerDay;
// 2019-04-06T00:00:00Z, the start of the current 1024-week GPS era (day of the last rollover).
inline constexpr std::int64_t kDefaultRolloverPivotNs = 1'554'508'800LL * kNsPerSecond;

}  // namespace insd::nmea
