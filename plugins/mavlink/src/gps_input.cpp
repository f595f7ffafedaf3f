#include "insd/mavlink_sink/gps_input.hpp"

#include <algorithm>
#include <cmath>

namespace insd::mavlink_sink {
namespace {

using mavlink::kGpsInput;

constexpr std::int64_t kUnixToGpsEpochNs = 315'964'800'000'000'000;  // 1980-01-06 in Unix time
constexpr std::int64_t kWeekNs = 604'800'000'000'000;
constexpr double kUnknownDop = 65535.0;  // UINT16_MAX: common.xml's "unknown" for hdop and vdop

bool finite(double x) { return std::isfinite(x); }
// sqrt of the larger variance, NaN when either is not a variance.
double sigma_of_max(double a, double b) {
  return finite(a) && finite(b) && a >= 0.0 && b >= 0.0 ? std::sqrt(std::max(a, b)) : kNaN;
}
double sigma(double var) { return sigma_of_max(var, var); }

}  // namespace

GpsTime gps_time(std::int64_t utc_ns) {
  const std::int64_t gps_ns = utc_ns + kGpsMinusUtcNs - kUnixToGpsEpochNs;
  if (utc_ns <= 0 || gps_ns < 0) return {};
  return {static_cast<std::uint16_t>(gps_ns / kWeekNs), static_cast<std::uint32_t>((gps_ns % kWeekNs) / 1'000'000)};
}

GpsInputPayload gps_input_payload(const NavState& nav, const GnssFix* fix, std::uint8_t gps_id) {
  GpsInputPayload p;
  std::uint16_t ignore = 0;
  auto put_or_ignore = [&](std::size_t offset, double value, std::uint16_t flag) {
    if (finite(value)) p.put(offset, static_cast<float>(value));
    else ignore |= flag;
  };

  const bool position = (nav.validity & kNavPositionValid) != 0 && finite(nav.lat_deg) && finite(nav.lon_deg);
  const bool altitude = position && finite(nav.alt_msl_m);
  p.put(kGpsInput.offset_of("time_usec"), static_cast<std::uint64_t>(nav.t_ns < 0 ? 0 : nav.t_ns / 1000));
  p.put(kGpsInput.offset_of("gps_id"), gps_id);
  const GpsTime t = gps_time(nav.utc_ns);
  p.put(kGpsInput.offset_of("time_week_ms"), t.week_ms);
  p.put(kGpsInput.offset_of("time_week"), t.week);
  // 1 (not 0) without a position: ArduPilot's AP_GPS_MAV takes fix_type as its GPS_Status, where 0
  // is NO_GPS (no receiver) and 1 NO_FIX.
  p.put(kGpsInput.offset_of("fix_type"), static_cast<std::uint8_t>(position ? (altitude ? 3 : 2) : 1));
  if (position) {
    p.put(kGpsInput.offset_of("lat"), static_cast<std::int32_t>(std::lround(nav.lat_deg * 1e7)));
    p.put(kGpsInput.offset_of("lon"), static_cast<std::int32_t>(std::lround(nav.lon_deg * 1e7)));
  }
  put_or_ignore(kGpsInput.offset_of("alt"), altitude ? nav.alt_msl_m : kNaN, mavlink::kGpsInputIgnoreAlt);
  put_or_ignore(kGpsInput.offset_of("horiz_accuracy"),
                position ? sigma_of_max(nav.pos_var_m2[0], nav.pos_var_m2[1]) : kNaN,
                mavlink::kGpsInputIgnoreHorizontalAccuracy);
  put_or_ignore(kGpsInput.offset_of("vert_accuracy"), altitude ? sigma(nav.pos_var_m2[2]) : kNaN,
                mavlink::kGpsInputIgnoreVerticalAccuracy);

  const bool velocity = (nav.validity & kNavVelocityValid) != 0 && finite(nav.v_ned_m_s[0]) &&
                        finite(nav.v_ned_m_s[1]) && finite(nav.v_ned_m_s[2]);
  if (velocity) {
    p.put(kGpsInput.offset_of("vn"), static_cast<float>(nav.v_ned_m_s[0]));
    p.put(kGpsInput.offset_of("ve"), static_cast<float>(nav.v_ned_m_s[1]));
    p.put(kGpsInput.offset_of("vd"), static_cast<float>(nav.v_ned_m_s[2]));
  } else {
    ignore |= mavlink::kGpsInputIgnoreVelHoriz | mavlink::kGpsInputIgnoreVelVert;
  }
  const double vel_sigma =
      velocity ? sigma_of_max(std::max(nav.vel_var_m2_s2[0], nav.vel_var_m2_s2[1]), nav.vel_var_m2_s2[2]) : kNaN;
  put_or_ignore(kGpsInput.offset_of("speed_accuracy"), vel_sigma, mavlink::kGpsInputIgnoreSpeedAccuracy);

  const double hdop = fix != nullptr ? static_cast<double>(fix->hdop) : kNaN;
  const double vdop = fix != nullptr ? static_cast<double>(fix->vdop) : kNaN;
  // An unknown DOP is flagged and also UINT16_MAX, as common.xml asks, for a receiver that reads
  // no flags.
  auto put_dop = [&](std::size_t offset, double dop, std::uint16_t flag) {
    p.put(offset, static_cast<float>(finite(dop) ? dop : kUnknownDop));
    if (!finite(dop)) ignore |= flag;
  };
  put_dop(kGpsInput.offset_of("hdop"), hdop, mavlink::kGpsInputIgnoreHdop);
  put_dop(kGpsInput.offset_of("vdop"), vdop, mavlink::kGpsInputIgnoreVdop);
  p.put(kGpsInput.offset_of("satellites_visible"), std::uint8_t{fix != nullptr ? fix->satellites : std::uint8_t{0}});
  p.put(kGpsInput.offset_of("ignore_flags"), ignore);

  if ((nav.validity & kNavHeadingValid) != 0 && finite(nav.euler_rad[2])) {
    const double deg = std::fmod(nav.euler_rad[2] * 180.0 / M_PI + 360.0, 360.0);
    const auto cdeg = static_cast<std::uint16_t>(std::lround(deg * 100.0) % 36000);
    p.put(kGpsInput.offset_of("yaw"), static_cast<std::uint16_t>(cdeg == 0 ? 36000 : cdeg));
  }
  return p;
}

}  // namespace insd::mavlink_sink
