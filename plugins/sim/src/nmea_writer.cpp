#include "insd/sim/nmea_writer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "insd/nmea/sentence.hpp"

namespace insd::sim {

namespace {

constexpr double kKnotsPerMps = 3600.0 / 1852.0;

struct Clock {
  int hh, mm, ss, ms;
  int day, month, year2;
};

Clock clock_of(std::int64_t utc_ns) {
  using namespace std::chrono;
  const std::int64_t ms_total = utc_ns / 1'000'000;
  const sys_days day_start = floor<days>(sys_time<milliseconds>(milliseconds(ms_total)));
  const year_month_day ymd{day_start};
  std::int64_t ms_of_day = ms_total - duration_cast<milliseconds>(day_start.time_since_epoch()).count();
  Clock c{};
  c.hh = static_cast<int>(ms_of_day / 3'600'000);
  c.mm = static_cast<int>(ms_of_day / 60'000 % 60);
  c.ss = static_cast<int>(ms_of_day / 1000 % 60);
  c.ms = static_cast<int>(ms_of_day % 1000);
  c.day = static_cast<int>(static_cast<unsigned>(ymd.day()));
  c.month = static_cast<int>(static_cast<unsigned>(ymd.month()));
  c.year2 = static_cast<int>(ymd.year()) % 100;
  return c;
}

// |angle| as whole degrees and minutes to 1e-4 (the receiver's resolution), carried correctly.
void degrees_minutes(double angle_deg, long long& deg, long long& min_e4) {
  const long long total = std::llround(std::abs(angle_deg) * 60.0 * 1e4);
  deg = total / 600'000;
  min_e4 = total % 600'000;
}

// "ddmm.mmmm,N,dddmm.mmmm,E": the position fields, as GGA and RMC both carry them.
struct LatLonField {
  char text[64];
};

LatLonField lat_lon_field(const NmeaEpoch& e) {
  long long lat_d, lat_m, lon_d, lon_m;
  degrees_minutes(e.lat_deg, lat_d, lat_m);
  degrees_minutes(e.lon_deg, lon_d, lon_m);
  LatLonField f{};
  std::snprintf(f.text, sizeof f.text, "%02lld%02lld.%04lld,%c,%03lld%02lld.%04lld,%c", lat_d, lat_m / 10'000,
                lat_m % 10'000, e.lat_deg < 0.0 ? 'S' : 'N', lon_d, lon_m / 10'000, lon_m % 10'000,
                e.lon_deg < 0.0 ? 'W' : 'E');
  return f;
}

// Appends "*hh" to the sentence in out[0..len) and returns the new length (0 if it did not fit).
std::size_t finish(char (&out)[kNmeaMaxLen], int len) {
  if (len <= 0 || static_cast<std::size_t>(len) + 3 >= kNmeaMaxLen) return 0;
  const std::uint8_t sum = nmea::checksum(std::string_view(out, static_cast<std::size_t>(len)));
  const int n = std::snprintf(out + len, kNmeaMaxLen - static_cast<std::size_t>(len), "*%02X",
                              static_cast<unsigned>(sum));
  return n == 3 ? static_cast<std::size_t>(len + 3) : 0;
}

}  // namespace

std::size_t format_gga(const NmeaEpoch& e, char (&out)[kNmeaMaxLen]) {
  const Clock c = clock_of(e.utc_ns);
  const int len = std::snprintf(out, kNmeaMaxLen, "$GPGGA,%02d%02d%02d.%03d,%s,1,%02u,%.2f,%.1f,M,%.1f,M,,", c.hh,
                                c.mm, c.ss, c.ms, lat_lon_field(e).text, static_cast<unsigned>(e.satellites),
                                static_cast<double>(e.hdop), e.alt_msl_m, e.geoid_separation_m);
  return finish(out, len);
}

std::size_t format_rmc(const NmeaEpoch& e, char (&out)[kNmeaMaxLen]) {
  const Clock c = clock_of(e.utc_ns);
  const int len = std::snprintf(out, kNmeaMaxLen, "$GPRMC,%02d%02d%02d.%03d,A,%s,%.2f,%.2f,%02d%02d%02d,,,A", c.hh,
                                c.mm, c.ss, c.ms, lat_lon_field(e).text, e.speed_m_s * kKnotsPerMps,
                                e.course_deg, c.day, c.month, c.year2);
  return finish(out, len);
}

}  // namespace insd::sim
