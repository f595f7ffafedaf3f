// What the mbed firmware would put on the bus, built with the shared protocol header: the frames
// of one IMU sample, status frames, and the kernel's error frames.
#pragma once

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "can/insd_mbed_protocol.hpp"
#include "insd/records.hpp"

namespace insd::test {

inline can_frame frame_of(std::uint32_t id, const std::uint8_t* data) {
  can_frame f{};
  f.can_id = id;
  f.len = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = data[i];
  return f;
}

struct MbedSample {
  std::uint16_t counter = 0;
  std::uint32_t time_us = 0;
  Vec3 gyro_rad_s{0.01, -0.02, 0.03};
  Vec3 accel_m_s2{0.1, 0.2, -9.81};
  std::optional<Vec3> mag_uT;
  std::optional<std::pair<double, double>> baro;  // pressure Pa, temperature degC (IMU_BARO, version 2)
};

inline MbedSample mbed_sample(std::uint16_t counter, std::uint32_t time_us) {
  MbedSample s;
  s.counter = counter;
  s.time_us = time_us;
  return s;
}

// TIME, GYRO, ACCEL (, MAG) (, BARO): the order the firmware sends them.
inline std::vector<can_frame> frames_of(const MbedSample& s) {
  std::vector<can_frame> out;
  std::uint8_t d[8];
  insd_mbed::SampleTime t;
  t.counter = s.counter;
  t.time_us = s.time_us;
  t.mag_in_sample = s.mag_uT.has_value();
  t.baro_in_sample = s.baro.has_value();
  insd_mbed::encode_sample_time(t, d);
  out.push_back(frame_of(insd_mbed::kIdImuTime, d));
  const auto vec = [&](std::uint32_t id, const Vec3& v) {
    insd_mbed::Vector3 x;
    x.counter = s.counter;
    x.x = static_cast<float>(v[0]);
    x.y = static_cast<float>(v[1]);
    x.z = static_cast<float>(v[2]);
    insd_mbed::encode_vector(id, x, d);
    out.push_back(frame_of(id, d));
  };
  vec(insd_mbed::kIdImuGyro, s.gyro_rad_s);
  vec(insd_mbed::kIdImuAccel, s.accel_m_s2);
  if (s.mag_uT) vec(insd_mbed::kIdImuMag, *s.mag_uT);
  if (s.baro) {
    insd_mbed::Baro b;
    b.counter = s.counter;
    b.pressure_pa = s.baro->first;
    b.temperature_degc = static_cast<float>(s.baro->second);
    insd_mbed::encode_baro(b, d);
    out.push_back(frame_of(insd_mbed::kIdImuBaro, d));
  }
  return out;
}

inline can_frame status_frame(std::uint32_t uptime_ms, std::uint8_t faults = 0, std::uint8_t tx_dropped = 0) {
  insd_mbed::MbedStatus st;
  st.uptime_ms = uptime_ms;
  st.state = faults ? insd_mbed::kStateSensorFault : insd_mbed::kStateRunning;
  st.faults = faults;
  st.tx_dropped = tx_dropped;
  std::uint8_t d[8];
  insd_mbed::encode_status(st, d);
  return frame_of(insd_mbed::kIdMbedStatus, d);
}

// An error frame as the kernel's CAN drivers send it (linux/can/error.h).
inline can_frame error_frame(canid_t classes, std::uint8_t controller = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = controller;
  return f;
}

}  // namespace insd::test
