// The value of a record as bytes, for bit-for-bit comparisons of two runs.
#pragma once

#include <string>

#include "insd/records.hpp"

namespace insd::test {

// The bytes of every field of a record (padding left out: it carries no value and is not copied
// deterministically), so two runs can be compared bit for bit.
inline std::string value_bytes(const SensorRecord& r) {
  std::string out;
  auto put = [&out](const auto& field) {
    out.append(reinterpret_cast<const char*>(&field), sizeof field);
  };
  put(r.kind);
  switch (r.kind) {
    case RecordKind::kImu:
      put(r.imu.t_ns), put(r.imu.gyro_rad_s), put(r.imu.accel_m_s2), put(r.imu.counter), put(r.imu.source_id),
          put(r.imu.flags);
      break;
    case RecordKind::kMag:
      put(r.mag.t_ns), put(r.mag.mag_uT), put(r.mag.counter), put(r.mag.source_id), put(r.mag.flags);
      break;
    case RecordKind::kGnss: {
      const GnssFix& g = r.gnss;
      put(g.t_ns), put(g.utc_ns), put(g.lat_deg), put(g.lon_deg), put(g.alt_hae_m), put(g.alt_msl_m),
          put(g.speed_m_s), put(g.course_deg), put(g.vel_down_m_s), put(g.hdop), put(g.vdop), put(g.pdop), put(g.fix_type),
          put(g.gga_quality), put(g.satellites), put(g.flags), put(g.source_id);
      break;
    }
    case RecordKind::kBaro:
      put(r.baro.t_ns), put(r.baro.pressure_pa), put(r.baro.temperature_degc), put(r.baro.counter),
          put(r.baro.source_id), put(r.baro.flags);
      break;
    default:
      put(r.truth.t_ns), put(r.truth.q_nb), put(r.truth.p_ned_m), put(r.truth.v_ned_m_s), put(r.truth.flags),
          put(r.truth.source_id);
  }
  return out;
}

}  // namespace insd::test
