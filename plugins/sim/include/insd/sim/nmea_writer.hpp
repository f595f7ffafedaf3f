// Formats a simulated GPS epoch as the NMEA-0183 sentences an LS20031 (MediaTek MT3318) sends:
// $GPGGA and $GPRMC with its field widths (ddmm.mmmm, hhmmss.sss, altitude to 0.1 m) and checksum,
// so the sim can drive insd's real NMEA parser (gps_via_nmea). No allocation: fixed buffers.
#pragma once

#include <cstddef>
#include <cstdint>

namespace insd::sim {

struct NmeaEpoch {
  std::int64_t utc_ns = 0;
  double lat_deg = 0.0, lon_deg = 0.0;
  double alt_msl_m = 0.0;
  double geoid_separation_m = 0.0;
  double speed_m_s = 0.0;
  double course_deg = 0.0;
  float hdop = 1.0f;
  std::uint8_t satellites = 0;
};

inline constexpr std::size_t kNmeaMaxLen = 96;  // NMEA allows 82 with CR LF; ours stay below

// Each writes one sentence without CR LF into `out` and returns its length (0 if it did not fit).
std::size_t format_gga(const NmeaEpoch& e, char (&out)[kNmeaMaxLen]);
std::size_t format_rmc(const NmeaEpoch& e, char (&out)[kNmeaMaxLen]);

}  // namespace insd::sim
