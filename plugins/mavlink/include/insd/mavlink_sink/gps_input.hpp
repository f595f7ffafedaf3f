// What insd's estimate becomes as MAVLink GPS_INPUT (#232, common.xml): insd as a GPS receiver
// for ArduPilot (GPS_TYPE = 14, MAV), the optional third output of the mavlink sink.
//
//   - lat, lon (degE7) and alt (MSL, NavState.alt_msl_m) of the estimate; vn, ve, vd its NED
//     velocity; horiz_accuracy sqrt(max(var N, var E)), vert_accuracy sqrt(var D) and
//     speed_accuracy sqrt(max of the velocity variances), from the estimator's covariance of the
//     GNSS-tied position (p_ned_m's: a GPS position is global, not the local track);
//   - hdop, vdop, satellites_visible: the receiver's own geometry (the latest GnssFix the sink
//     was given; ArduPilot's GPS checks need them), ignored (and UINT16_MAX) while none is known;
//   - fix_type 3 (2 without an MSL altitude) with a valid position, else 1 (no fix; 0 would tell
//     ArduPilot there is no GPS at all);
//   - time_week / time_week_ms: GPS time of the estimate's UTC (utc_ns + the 18 s GPS-UTC leap
//     seconds; ArduPilot corrects the link's jitter with it once fix_type >= 3); yaw (extension)
//     in cdeg from north, 36000 for north, 0 when the heading is not referenced (ArduPilot fuses
//     it only as GPS yaw, EK3_SRCn_YAW = 2 or 3);
//   - ignore_flags: every part that is NaN or unknown, so ArduPilot never takes a NaN.
#pragma once

#include <cstdint>

#include "insd/mavlink/frame.hpp"
#include "insd/mavlink/messages.hpp"
#include "insd/records.hpp"

namespace insd::mavlink_sink {

using GpsInputPayload = mavlink::Payload<mavlink::kGpsInput>;

inline constexpr std::int64_t kGpsMinusUtcNs = 18'000'000'000;  // leap seconds since 2017-01-01

struct GpsTime {
  std::uint16_t week = 0;
  std::uint32_t week_ms = 0;
};
// GPS week and time of week of a UTC time in ns since the Unix epoch ({0, 0} before GPS's epoch).
GpsTime gps_time(std::int64_t utc_ns);

// `fix`: the receiver's latest fix (hdop, vdop, satellites), or nullptr when none has been seen.
GpsInputPayload gps_input_payload(const NavState& nav, const GnssFix* fix, std::uint8_t gps_id);

}  // namespace insd::mavlink_sink
