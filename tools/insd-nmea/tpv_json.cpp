#include "tpv_json.hpp"

#include <cmath>
#include <cstdio>

#include "insd/nmea/fields.hpp"

namespace insd::nmea {
namespace {

void field(std::string& out, const char* name, double v, int decimals) {
  if (std::isnan(v)) return;
  char b[64];
  std::snprintf(b, sizeof b, ",\"%s\":%.*f", name, decimals, v);
  out += b;
}

}  // namespace

std::string iso8601_utc(std::int64_t utc_ns) {
  constexpr std::int64_t kDay = 86'400'000'000'000LL;
  std::int64_t days = utc_ns / kDay;
  std::int64_t ns = utc_ns % kDay;
  if (ns < 0) ns += kDay, --days;
  const CivilDate date = civil_from_days(days);
  const std::int64_t s = ns / 1'000'000'000;
  char b[64];
  std::snprintf(b, sizeof b, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", date.year, date.month, date.day, static_cast<int>(s / 3600),
                static_cast<int>(s / 60 % 60), static_cast<int>(s % 60), static_cast<int>(ns / 1'000'000 % 1000));
  return b;
}

std::string tpv_json(const insd::GnssFix& f) {
  std::string out = "{\"class\":\"TPV\"";
  const int mode = f.fix_type == FixType::kNone ? 1 : static_cast<int>(f.fix_type);
  out += ",\"mode\":" + std::to_string(mode);
  if (f.flags & kGnssHasUtcDate) out += ",\"time\":\"" + iso8601_utc(f.utc_ns) + "\"";
  field(out, "lat", f.lat_deg, 9);
  field(out, "lon", f.lon_deg, 9);
  field(out, "altHAE", f.alt_hae_m, 3);
  field(out, "altMSL", f.alt_msl_m, 3);
  field(out, "speed", f.speed_m_s, 3);
  field(out, "track", f.course_deg, 4);
  // gpsd's climb is up-positive; insd carries NED down-positive (PUBX,00's vVel).
  if (f.flags & kGnssHasVerticalVelocity) field(out, "climb", -f.vel_down_m_s, 3);
  out += "}";
  return out;
}

}  // namespace insd::nmea
