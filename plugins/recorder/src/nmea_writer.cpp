#include "insd/recorder/nmea_writer.hpp"

#include <cmath>
#include <cstdio>

#include "insd/nmea/fields.hpp"
#include "insd/nmea/messages.hpp"
#include "insd/recorder/number_format.hpp"

namespace insd::recorder {

namespace {

constexpr std::int64_t kNsPerDay = 86'400LL * 1'000'000'000LL;

std::int64_t fix_time_ns(const GnssFix& f) { return f.utc_ns != 0 ? f.utc_ns : f.t_ns; }

// hhmmss.sss
void append_time(std::string& out, std::int64_t t_ns) {
  std::int64_t tod = t_ns % kNsPerDay;
  if (tod < 0) tod += kNsPerDay;
  const std::int64_t ms = tod / 1'000'000;
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d%02d%02d.%03d", static_cast<int>(ms / 3'600'000),
                static_cast<int>(ms / 60'000 % 60), static_cast<int>(ms / 1000 % 60), static_cast<int>(ms % 1000));
  out += buf;
}

// ddmmyy of the day t_ns falls in.
void append_date(std::string& out, std::int64_t t_ns) {
  const nmea::CivilDate date = nmea::civil_from_days(t_ns / kNsPerDay);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d%02d%02d", date.day, date.month, date.year % 100);
  out += buf;
}

// ddmm.mmmmmmm,N / dddmm.mmmmmmm,E
void append_angle(std::string& out, double deg, bool latitude) {
  const char hemi = latitude ? (deg < 0 ? 'S' : 'N') : (deg < 0 ? 'W' : 'E');
  const double a = std::abs(deg);
  int whole = static_cast<int>(a);
  double minutes = (a - whole) * 60.0;
  // Rounding to 7 decimals can make 60.0000000 minutes: carry into the degrees.
  if (std::round(minutes * 1e7) >= 60.0 * 1e7) {
    minutes = 0.0;
    ++whole;
  }
  char buf[8];
  std::snprintf(buf, sizeof buf, latitude ? "%02d" : "%03d", whole);
  out += buf;
  if (minutes < 10.0) out += '0';
  append_fixed(out, minutes, 7);
  out += ',';
  out += hemi;
}

bool has_position(const GnssFix& f) {
  return f.fix_type != FixType::kNone && std::isfinite(f.lat_deg) && std::isfinite(f.lon_deg);
}

// "ddmm.mmmmmmm,N,dddmm.mmmmmmm,E", or the four fields empty without a position.
void append_position(std::string& b, const GnssFix& f, bool pos) {
  if (pos) {
    append_angle(b, f.lat_deg, true);
    b += ',';
    append_angle(b, f.lon_deg, false);
  } else {
    b += ",,,";
  }
}

}  // namespace

std::string with_checksum(std::string_view body) {
  unsigned char sum = 0;
  for (const char c : body) sum = static_cast<unsigned char>(sum ^ static_cast<unsigned char>(c));
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X", sum);
  std::string out = "$";
  out += body;
  out += tail;
  return out;
}

std::string gga_sentence(const GnssFix& f) {
  std::string b = "GPGGA,";
  append_time(b, fix_time_ns(f));
  b += ',';
  const bool pos = has_position(f);
  append_position(b, f, pos);
  b += ',';
  int quality = f.gga_quality;
  if (!pos) quality = 0;
  else if (quality == 0) quality = (f.flags & kGnssDifferential) != 0 ? 2 : 1;
  append_int(b, quality);
  b += ',';
  char sats[8];
  std::snprintf(sats, sizeof sats, "%02u", static_cast<unsigned>(f.satellites));
  b += sats;
  b += ',';
  append_float(b, f.hdop, true);
  b += ',';
  // Altitude above MSL and the geoid separation, so alt_hae = alt_msl + sep comes back.
  double msl = f.alt_msl_m, sep = f.alt_hae_m - f.alt_msl_m;
  if (std::isnan(msl) && std::isfinite(f.alt_hae_m)) msl = f.alt_hae_m, sep = 0.0;
  if (pos && f.fix_type == FixType::k3D && std::isfinite(msl)) {
    append_double(b, msl);
    b += ",M,";
    if (std::isfinite(sep)) append_double(b, sep);
    b += ",M,,";
  } else {
    b += ",M,,M,,";
  }
  return with_checksum(b);
}

std::string rmc_sentence(const GnssFix& f) {
  std::string b = "GPRMC,";
  append_time(b, fix_time_ns(f));
  const bool pos = has_position(f);
  b += pos ? ",A," : ",V,";
  append_position(b, f, pos);
  b += ',';
  if (std::isfinite(f.speed_m_s)) append_double(b, f.speed_m_s / nmea::kKnotToMetrePerSecond);
  b += ',';
  if (std::isfinite(f.course_deg)) append_double(b, f.course_deg);
  b += ',';
  if ((f.flags & kGnssHasUtcDate) != 0 && f.utc_ns != 0) append_date(b, f.utc_ns);
  b += ",,,";
  b += !pos ? 'N' : ((f.flags & kGnssDifferential) != 0 ? 'D' : 'A');
  return with_checksum(b);
}

std::string pubx_position_sentence(const GnssFix& f) {
  std::string b = "PUBX,00,";
  append_time(b, fix_time_ns(f));
  const bool pos = has_position(f);
  b += ',';
  append_position(b, f, pos);
  b += ',';
  const bool three_d = pos && f.fix_type == FixType::k3D && std::isfinite(f.alt_hae_m);
  if (three_d) append_double(b, f.alt_hae_m);
  b += ',';
  const bool diff = (f.flags & kGnssDifferential) != 0;
  b += !pos ? "NF" : three_d ? (diff ? "D3" : "G3") : (diff ? "D2" : "G2");
  b += ",,,";  // hAcc, vAcc: not carried by GnssFix
  if (std::isfinite(f.speed_m_s)) append_double(b, f.speed_m_s * 3.6);
  b += ',';
  if (std::isfinite(f.course_deg)) append_double(b, f.course_deg);
  b += ',';
  if ((f.flags & kGnssHasVerticalVelocity) != 0 && std::isfinite(f.vel_down_m_s)) {
    append_double(b, f.vel_down_m_s);
  }
  b += ",,";
  append_float(b, f.hdop, true);
  b += ',';
  append_float(b, f.vdop, true);
  b += ",,";
  append_int(b, f.satellites);
  b += ",0,0";
  return with_checksum(b);
}

}  // namespace insd::recorder
