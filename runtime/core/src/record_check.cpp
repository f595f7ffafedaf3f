#include "insd/core/record_check.hpp"

#include <cmath>

namespace insd::core {
namespace {

bool finite3(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
double norm3(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
// NaN (unknown) or finite, never infinite.
bool known_or_nan(double v) { return !std::isinf(v); }

// later - earlier for later >= earlier, without signed overflow on garbage timestamps.
std::uint64_t ahead_by(std::int64_t later, std::int64_t earlier) {
  return static_cast<std::uint64_t>(later) - static_cast<std::uint64_t>(earlier);
}
constexpr auto kFarAhead = static_cast<std::uint64_t>(TimeGate::kFarAheadNs);

RejectReason vector_check(const Vec3& v, double limit) {
  if (!finite3(v)) return RejectReason::kNonFinite;
  return norm3(v) > limit ? RejectReason::kOutOfRange : RejectReason::kNone;
}

RejectReason check_gnss(const GnssFix& f, const RecordLimits& lim) {
  const double fields[] = {f.lat_deg, f.lon_deg, f.alt_hae_m, f.alt_msl_m, f.speed_m_s, f.course_deg, f.vel_down_m_s,
                           static_cast<double>(f.hdop), static_cast<double>(f.vdop), static_cast<double>(f.pdop)};
  for (double v : fields)
    if (!known_or_nan(v)) return RejectReason::kNonFinite;
  if (f.fix_type != FixType::kNone && !(std::isfinite(f.lat_deg) && std::isfinite(f.lon_deg)))
    return RejectReason::kNonFinite;
  // Comparisons are false for NaN, so unknown fields pass the range checks.
  if (std::abs(f.lat_deg) > 90.0 || std::abs(f.lon_deg) > 180.0) return RejectReason::kOutOfRange;
  if (std::abs(f.alt_hae_m) > lim.altitude_m || std::abs(f.alt_msl_m) > lim.altitude_m) return RejectReason::kOutOfRange;
  if (f.speed_m_s < 0.0 || f.speed_m_s > lim.speed_m_s) return RejectReason::kOutOfRange;
  if (std::abs(f.course_deg) > 360.0) return RejectReason::kOutOfRange;
  if (std::abs(f.vel_down_m_s) > lim.speed_m_s) return RejectReason::kOutOfRange;
  if (f.hdop < 0.0f || f.vdop < 0.0f || f.pdop < 0.0f) return RejectReason::kOutOfRange;
  return RejectReason::kNone;
}

RejectReason check_truth(const Truth& t) {
  for (double v : t.q_nb)
    if (!known_or_nan(v)) return RejectReason::kNonFinite;
  for (const Vec3* v : {&t.p_ned_m, &t.v_ned_m_s})
    for (double x : *v)
      if (!known_or_nan(x)) return RejectReason::kNonFinite;
  return RejectReason::kNone;
}

RejectReason check_baro(const BaroSample& b, const RecordLimits& lim) {
  if (!std::isfinite(b.pressure_pa) || !std::isfinite(b.temperature_degc)) return RejectReason::kNonFinite;
  if (b.pressure_pa < lim.pressure_min_pa || b.pressure_pa > lim.pressure_max_pa) return RejectReason::kOutOfRange;
  if (b.temperature_degc < lim.temperature_min_degc || b.temperature_degc > lim.temperature_max_degc)
    return RejectReason::kOutOfRange;
  return RejectReason::kNone;
}

}  // namespace

const char* reject_reason_name(RejectReason r) {
  switch (r) {
    case RejectReason::kNone: return "none";
    case RejectReason::kNonFinite: return "non-finite value (NaN or Inf)";
    case RejectReason::kOutOfRange: return "value out of any sensor's range";
    case RejectReason::kTimeBackwards: return "timestamp behind the stream's";
    case RejectReason::kTimeFarAhead: return "timestamp far ahead of the stream's";
  }
  return "unknown";
}

RejectReason check_record_values(const SensorRecord& r, const RecordLimits& limits) {
  switch (r.kind) {
    case RecordKind::kImu:
      if (RejectReason g = vector_check(r.imu.gyro_rad_s, limits.gyro_rad_s); g != RejectReason::kNone) return g;
      return vector_check(r.imu.accel_m_s2, limits.accel_m_s2);
    case RecordKind::kMag: return vector_check(r.mag.mag_uT, limits.mag_uT);
    case RecordKind::kGnss: return check_gnss(r.gnss, limits);
    case RecordKind::kTruth: return check_truth(r.truth);
    case RecordKind::kBaro: return check_baro(r.baro, limits);
    default: return RejectReason::kOutOfRange;  // not a sensor record kind at all
  }
}

RejectReason TimeGate::admit(std::int64_t t_ns) {
  if (last_ns_ == kNone) {
    last_ns_ = t_ns;
    return RejectReason::kNone;
  }
  if (t_ns < last_ns_) return RejectReason::kTimeBackwards;
  if (ahead_by(t_ns, last_ns_) <= kFarAhead) {
    suspect_records_ = 0;  // on the stream's own time: a far record before it was a glitch
    last_ns_ = t_ns;
    return RejectReason::kNone;
  }
  const bool continues_suspect =
      suspect_records_ > 0 && t_ns >= suspect_ns_ && ahead_by(t_ns, suspect_ns_) <= kFarAhead;
  suspect_records_ = continues_suspect ? suspect_records_ + 1 : 1;
  suspect_ns_ = t_ns;
  if (suspect_records_ < kConfirmRecords) return RejectReason::kTimeFarAhead;
  // Enough records agree on the new time: the stream really moved on (a gap, a clock step).
  suspect_records_ = 0;
  last_ns_ = t_ns;
  return RejectReason::kNone;
}

}  // namespace insd::core
