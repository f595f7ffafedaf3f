// insd <-> mbed CAN protocol: the IMU frames the mbed sends and insd decodes.
//
// One header for both ends: the mbed firmware (C++14, no heap, no exceptions, no standard library
// beyond <stdint.h>/<stddef.h>) encodes with it, insd decodes with it. The same layout is written
// as a DBC file beside it (insd_mbed.dbc) for bus tools (cantools, SavvyCAN, Vector); a test checks
// that the two agree signal by signal.
//
// Layout: classic CAN, 11-bit identifiers, DLC 8, every signal little-endian (DBC "@1", Intel).
// One IMU sample is three frames sharing a 16-bit sample counter, sent in this order:
//   0x100 IMU_TIME   counter, the mbed's sample time (us, free-running 32-bit, wraps in 71.6 min),
//                    flags (a magnetometer frame belongs to this sample; saturation)
//   0x101 IMU_GYRO   counter, angular rate x/y/z   (int16, 0.001 rad/s: +-32.767 rad/s = +-1877 deg/s)
//   0x102 IMU_ACCEL  counter, specific force x/y/z (int16, 0.005 m/s^2: +-163.8 m/s^2 = +-16.7 g)
// plus, for the samples where the magnetometer has a new reading (flag in IMU_TIME):
//   0x103 IMU_MAG    counter, magnetic field x/y/z (int16, 0.05 uT: +-1638 uT)
// and, for the samples where the barometer has a new reading (flag in IMU_TIME; version 2):
//   0x104 IMU_BARO   counter, pressure (uint32, 0.01 Pa), temperature (int16, 0.01 degC: +-327 degC)
//                    compensated by the mbed's driver; its time is the IMU sample's
// and, once a second:
//   0x110 MBED_STATUS uptime (ms), state, fault bits, frames the mbed could not send, protocol version
// The time has its own frame because counter + three 16-bit axes already fill 8 bytes. Lower
// identifiers win arbitration, so the time of a sample is never queued behind its data.
// Axes are the sensor board's chip frame; insd's `mounting` rotates them to body FRD.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace insd_mbed {

// 2: IMU_BARO and IMU_TIME.BaroInSample. A version-1 mbed never sets the flag, so its stream
//    decodes as before.
constexpr uint8_t kProtocolVersion = 2;

constexpr uint32_t kIdImuTime = 0x100;
constexpr uint32_t kIdImuGyro = 0x101;
constexpr uint32_t kIdImuAccel = 0x102;
constexpr uint32_t kIdImuMag = 0x103;
constexpr uint32_t kIdImuBaro = 0x104;
constexpr uint32_t kIdMbedStatus = 0x110;
constexpr uint8_t kFrameDlc = 8;

// One signal, exactly as in the DBC: start bit (LSB, Intel numbering), length, sign, physical =
// raw * factor + offset.
struct Signal {
  uint32_t frame_id;
  const char* frame;
  const char* name;
  uint8_t start_bit;
  uint8_t length;
  bool is_signed;
  double factor;
  double offset;
  const char* unit;
};

// Indices into kSignals.
enum SignalIndex : uint8_t {
  kTimeCounter, kTimeUs, kTimeMagInSample, kTimeGyroSaturated, kTimeAccelSaturated, kTimeMagSaturated,
  kTimeBaroInSample,
  kGyroCounter, kGyroX, kGyroY, kGyroZ,
  kAccelCounter, kAccelX, kAccelY, kAccelZ,
  kMagCounter, kMagX, kMagY, kMagZ,
  kBaroCounter, kBaroPressure, kBaroTemperature,
  kStatusUptime, kStatusState, kStatusFaults, kStatusTxDropped, kStatusProtocolVersion,
  kSignalCount
};

constexpr double kGyroScale_rad_s = 0.001;
constexpr double kAccelScale_m_s2 = 0.005;
constexpr double kMagScale_uT = 0.05;
constexpr double kPressureScale_Pa = 0.01;
constexpr double kTemperatureScale_degC = 0.01;

constexpr Signal kSignals[kSignalCount] = {
    {kIdImuTime, "IMU_TIME", "Counter", 0, 16, false, 1.0, 0.0, ""},
    {kIdImuTime, "IMU_TIME", "TimeUs", 16, 32, false, 1.0, 0.0, "us"},
    {kIdImuTime, "IMU_TIME", "MagInSample", 48, 1, false, 1.0, 0.0, ""},
    {kIdImuTime, "IMU_TIME", "GyroSaturated", 49, 1, false, 1.0, 0.0, ""},
    {kIdImuTime, "IMU_TIME", "AccelSaturated", 50, 1, false, 1.0, 0.0, ""},
    {kIdImuTime, "IMU_TIME", "MagSaturated", 51, 1, false, 1.0, 0.0, ""},
    {kIdImuTime, "IMU_TIME", "BaroInSample", 52, 1, false, 1.0, 0.0, ""},
    {kIdImuGyro, "IMU_GYRO", "Counter", 0, 16, false, 1.0, 0.0, ""},
    {kIdImuGyro, "IMU_GYRO", "RateX", 16, 16, true, kGyroScale_rad_s, 0.0, "rad/s"},
    {kIdImuGyro, "IMU_GYRO", "RateY", 32, 16, true, kGyroScale_rad_s, 0.0, "rad/s"},
    {kIdImuGyro, "IMU_GYRO", "RateZ", 48, 16, true, kGyroScale_rad_s, 0.0, "rad/s"},
    {kIdImuAccel, "IMU_ACCEL", "Counter", 0, 16, false, 1.0, 0.0, ""},
    {kIdImuAccel, "IMU_ACCEL", "AccelX", 16, 16, true, kAccelScale_m_s2, 0.0, "m/s^2"},
    {kIdImuAccel, "IMU_ACCEL", "AccelY", 32, 16, true, kAccelScale_m_s2, 0.0, "m/s^2"},
    {kIdImuAccel, "IMU_ACCEL", "AccelZ", 48, 16, true, kAccelScale_m_s2, 0.0, "m/s^2"},
    {kIdImuMag, "IMU_MAG", "Counter", 0, 16, false, 1.0, 0.0, ""},
    {kIdImuMag, "IMU_MAG", "MagX", 16, 16, true, kMagScale_uT, 0.0, "uT"},
    {kIdImuMag, "IMU_MAG", "MagY", 32, 16, true, kMagScale_uT, 0.0, "uT"},
    {kIdImuMag, "IMU_MAG", "MagZ", 48, 16, true, kMagScale_uT, 0.0, "uT"},
    {kIdImuBaro, "IMU_BARO", "Counter", 0, 16, false, 1.0, 0.0, ""},
    {kIdImuBaro, "IMU_BARO", "Pressure", 16, 32, false, kPressureScale_Pa, 0.0, "Pa"},
    {kIdImuBaro, "IMU_BARO", "Temperature", 48, 16, true, kTemperatureScale_degC, 0.0, "degC"},
    {kIdMbedStatus, "MBED_STATUS", "UptimeMs", 0, 32, false, 1.0, 0.0, "ms"},
    {kIdMbedStatus, "MBED_STATUS", "State", 32, 8, false, 1.0, 0.0, ""},
    {kIdMbedStatus, "MBED_STATUS", "Faults", 40, 8, false, 1.0, 0.0, ""},
    {kIdMbedStatus, "MBED_STATUS", "TxDropped", 48, 8, false, 1.0, 0.0, ""},
    {kIdMbedStatus, "MBED_STATUS", "ProtocolVersion", 56, 8, false, 1.0, 0.0, ""},
};

enum MbedState : uint8_t { kStateBooting = 0, kStateRunning = 1, kStateSensorFault = 2, kStateCalibrating = 3 };
enum MbedFault : uint8_t {
  kFaultGyro = 1u << 0,        // gyro chip not answering
  kFaultAccel = 1u << 1,
  kFaultMag = 1u << 2,
  kFaultTxOverflow = 1u << 3,  // the mbed's CAN transmit queue overflowed
  kFaultSampleLate = 1u << 4,  // the mbed missed its own sampling deadline
};

struct SampleTime {
  uint16_t counter = 0;
  uint32_t time_us = 0;
  bool mag_in_sample = false;
  bool gyro_saturated = false;
  bool accel_saturated = false;
  bool mag_saturated = false;
  bool baro_in_sample = false;  // version 2
};

// Gyro (rad/s), accelerometer (m/s^2) or magnetometer (uT): which one is given by the frame id.
struct Vector3 {
  uint16_t counter = 0;
  float x = 0.0f, y = 0.0f, z = 0.0f;
};

// A barometer reading, as the mbed's driver compensated it.
struct Baro {
  uint16_t counter = 0;
  double pressure_pa = 0.0;  // 0.01 Pa steps need more digits than a float has
  float temperature_degc = 0.0f;
};

struct MbedStatus {
  uint32_t uptime_ms = 0;
  uint8_t state = kStateBooting;
  uint8_t faults = 0;
  uint8_t tx_dropped = 0;  // since the previous status frame, saturating at 255
  uint8_t protocol_version = kProtocolVersion;
};

// ---- bit packing (little-endian signals in an 8-byte payload) ----

inline uint64_t load_payload(const uint8_t* data) {
  uint64_t w = 0;
  for (int i = 7; i >= 0; --i) w = (w << 8) | data[i];
  return w;
}

inline void store_payload(uint64_t w, uint8_t* data) {
  for (int i = 0; i < 8; ++i) {
    data[i] = static_cast<uint8_t>(w & 0xFFu);
    w >>= 8;
  }
}

inline uint64_t mask_of(uint8_t length) { return length >= 64 ? ~uint64_t{0} : (uint64_t{1} << length) - 1u; }

inline int64_t raw_of(uint64_t payload, const Signal& s) {
  const uint64_t raw = (payload >> s.start_bit) & mask_of(s.length);
  if (s.is_signed && (raw >> (s.length - 1)) != 0) return static_cast<int64_t>(raw | ~mask_of(s.length));
  return static_cast<int64_t>(raw);
}

inline void put_raw(uint64_t& payload, const Signal& s, int64_t raw) {
  const uint64_t m = mask_of(s.length) << s.start_bit;
  payload = (payload & ~m) | ((static_cast<uint64_t>(raw) << s.start_bit) & m);
}

// Physical value -> raw, rounded to nearest and clamped to the signal's range. Returns false when
// the value was clamped (saturated) or not a number (sent as 0).
inline bool physical_to_raw(double value, const Signal& s, int64_t& raw) {
  if (value != value) {  // NaN, without <cmath>
    raw = 0;
    return false;
  }
  const int64_t lo = s.is_signed ? -static_cast<int64_t>(uint64_t{1} << (s.length - 1)) : 0;
  const int64_t hi = s.is_signed ? static_cast<int64_t>((uint64_t{1} << (s.length - 1)) - 1u)
                                 : static_cast<int64_t>(mask_of(s.length));
  const double counts = (value - s.offset) / s.factor;
  if (counts >= static_cast<double>(hi)) { raw = hi; return counts < static_cast<double>(hi) + 0.5; }
  if (counts <= static_cast<double>(lo)) { raw = lo; return counts > static_cast<double>(lo) - 0.5; }
  raw = static_cast<int64_t>(counts >= 0.0 ? counts + 0.5 : counts - 0.5);
  return true;
}

inline double raw_to_physical(int64_t raw, const Signal& s) { return static_cast<double>(raw) * s.factor + s.offset; }

// ---- frames ----

inline void encode_sample_time(const SampleTime& t, uint8_t* data) {
  uint64_t w = 0;
  put_raw(w, kSignals[kTimeCounter], t.counter);
  put_raw(w, kSignals[kTimeUs], t.time_us);
  put_raw(w, kSignals[kTimeMagInSample], t.mag_in_sample ? 1 : 0);
  put_raw(w, kSignals[kTimeGyroSaturated], t.gyro_saturated ? 1 : 0);
  put_raw(w, kSignals[kTimeAccelSaturated], t.accel_saturated ? 1 : 0);
  put_raw(w, kSignals[kTimeMagSaturated], t.mag_saturated ? 1 : 0);
  put_raw(w, kSignals[kTimeBaroInSample], t.baro_in_sample ? 1 : 0);
  store_payload(w, data);
}

inline bool decode_sample_time(const uint8_t* data, uint8_t dlc, SampleTime& t) {
  if (dlc != kFrameDlc) return false;
  const uint64_t w = load_payload(data);
  t.counter = static_cast<uint16_t>(raw_of(w, kSignals[kTimeCounter]));
  t.time_us = static_cast<uint32_t>(raw_of(w, kSignals[kTimeUs]));
  t.mag_in_sample = raw_of(w, kSignals[kTimeMagInSample]) != 0;
  t.gyro_saturated = raw_of(w, kSignals[kTimeGyroSaturated]) != 0;
  t.accel_saturated = raw_of(w, kSignals[kTimeAccelSaturated]) != 0;
  t.mag_saturated = raw_of(w, kSignals[kTimeMagSaturated]) != 0;
  t.baro_in_sample = raw_of(w, kSignals[kTimeBaroInSample]) != 0;
  return true;
}

// First signal (the counter) of a vector frame; -1 for any other id.
inline int vector_signals(uint32_t frame_id) {
  switch (frame_id) {
    case kIdImuGyro: return kGyroCounter;
    case kIdImuAccel: return kAccelCounter;
    case kIdImuMag: return kMagCounter;
    default: return -1;
  }
}

// Encodes a gyro, accelerometer or magnetometer frame. Returns false if an axis saturated (it is
// sent clamped to the range) or the id is not a vector frame (nothing written).
inline bool encode_vector(uint32_t frame_id, const Vector3& v, uint8_t* data) {
  const int first = vector_signals(frame_id);
  if (first < 0) return false;
  uint64_t w = 0;
  put_raw(w, kSignals[first], v.counter);
  const float axes[3] = {v.x, v.y, v.z};
  bool exact = true;
  for (int i = 0; i < 3; ++i) {
    int64_t raw = 0;
    exact = physical_to_raw(static_cast<double>(axes[i]), kSignals[first + 1 + i], raw) && exact;
    put_raw(w, kSignals[first + 1 + i], raw);
  }
  store_payload(w, data);
  return exact;
}

inline bool decode_vector(uint32_t frame_id, const uint8_t* data, uint8_t dlc, Vector3& v) {
  const int first = vector_signals(frame_id);
  if (first < 0 || dlc != kFrameDlc) return false;
  const uint64_t w = load_payload(data);
  v.counter = static_cast<uint16_t>(raw_of(w, kSignals[first]));
  v.x = static_cast<float>(raw_to_physical(raw_of(w, kSignals[first + 1]), kSignals[first + 1]));
  v.y = static_cast<float>(raw_to_physical(raw_of(w, kSignals[first + 2]), kSignals[first + 2]));
  v.z = static_cast<float>(raw_to_physical(raw_of(w, kSignals[first + 3]), kSignals[first + 3]));
  return true;
}

// Returns false when a value was clamped to its signal's range (or was NaN, sent as 0).
inline bool encode_baro(const Baro& b, uint8_t* data) {
  uint64_t w = 0;
  put_raw(w, kSignals[kBaroCounter], b.counter);
  int64_t pressure = 0, temperature = 0;
  const bool p_ok = physical_to_raw(b.pressure_pa, kSignals[kBaroPressure], pressure);
  const bool t_ok = physical_to_raw(static_cast<double>(b.temperature_degc), kSignals[kBaroTemperature], temperature);
  put_raw(w, kSignals[kBaroPressure], pressure);
  put_raw(w, kSignals[kBaroTemperature], temperature);
  store_payload(w, data);
  return p_ok && t_ok;
}

inline bool decode_baro(const uint8_t* data, uint8_t dlc, Baro& b) {
  if (dlc != kFrameDlc) return false;
  const uint64_t w = load_payload(data);
  b.counter = static_cast<uint16_t>(raw_of(w, kSignals[kBaroCounter]));
  b.pressure_pa = raw_to_physical(raw_of(w, kSignals[kBaroPressure]), kSignals[kBaroPressure]);
  b.temperature_degc = static_cast<float>(raw_to_physical(raw_of(w, kSignals[kBaroTemperature]), kSignals[kBaroTemperature]));
  return true;
}

inline void encode_status(const MbedStatus& s, uint8_t* data) {
  uint64_t w = 0;
  put_raw(w, kSignals[kStatusUptime], s.uptime_ms);
  put_raw(w, kSignals[kStatusState], s.state);
  put_raw(w, kSignals[kStatusFaults], s.faults);
  put_raw(w, kSignals[kStatusTxDropped], s.tx_dropped);
  put_raw(w, kSignals[kStatusProtocolVersion], s.protocol_version);
  store_payload(w, data);
}

inline bool decode_status(const uint8_t* data, uint8_t dlc, MbedStatus& s) {
  if (dlc != kFrameDlc) return false;
  const uint64_t w = load_payload(data);
  s.uptime_ms = static_cast<uint32_t>(raw_of(w, kSignals[kStatusUptime]));
  s.state = static_cast<uint8_t>(raw_of(w, kSignals[kStatusState]));
  s.faults = static_cast<uint8_t>(raw_of(w, kSignals[kStatusFaults]));
  s.tx_dropped = static_cast<uint8_t>(raw_of(w, kSignals[kStatusTxDropped]));
  s.protocol_version = static_cast<uint8_t>(raw_of(w, kSignals[kStatusProtocolVersion]));
  return true;
}

}  // namespace insd_mbed
