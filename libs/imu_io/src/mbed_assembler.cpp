#include "insd/imu_io/mbed_assembler.hpp"

#include <linux/can/error.h>

#include <algorithm>

namespace insd::imu_io {

using namespace insd_mbed;

void MbedFrameAssembler::on_frame(const can_frame& f, std::int64_t rx_ns, Output& out) {
  out.n = 0;
  ++stream_.frames;
  if (f.can_id & CAN_ERR_FLAG) {
    on_error_frame(f);
    return;
  }
  const std::uint32_t id = f.can_id & CAN_EFF_MASK;
  const bool ours = id == kIdImuTime || id == kIdImuGyro || id == kIdImuAccel || id == kIdImuMag || id == kIdImuBaro ||
                    id == kIdMbedStatus;
  if (!ours) {
    ++stream_.unknown_ids;
    return;
  }
  if ((f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) || f.len != kFrameDlc) {
    ++stream_.malformed;
    return;
  }
  if (id == kIdMbedStatus) {
    on_status(f, rx_ns);
    return;
  }
  if (id == kIdImuTime) {
    SampleTime t;
    decode_sample_time(f.data, f.len, t);
    on_part(kTime, t.counter, f, rx_ns, out);
    return;
  }
  if (id == kIdImuBaro) {
    Baro b;
    decode_baro(f.data, f.len, b);
    on_part(kBaro, b.counter, f, rx_ns, out);
    return;
  }
  Vector3 v;
  decode_vector(id, f.data, f.len, v);
  on_part(id == kIdImuGyro ? kGyro : id == kIdImuAccel ? kAccel : kMag, v.counter, f, rx_ns, out);
}

void MbedFrameAssembler::resync() {
  for (Open& s : open_) s = Open{};
  have_last_ = false;
  ++stream_.resyncs;
}

MbedFrameAssembler::Open* MbedFrameAssembler::slot_for(std::uint16_t counter) {
  Open* free_slot = nullptr;
  Open* oldest = nullptr;
  for (Open& s : open_) {
    if (s.used && s.counter == counter) return &s;
    if (!s.used && !free_slot) free_slot = &s;
    if (s.used && (!oldest || static_cast<std::int16_t>(s.counter - oldest->counter) < 0)) oldest = &s;
  }
  if (free_slot) return free_slot;
  // Full: the oldest open sample will not complete in time.
  abandon(*oldest);
  return oldest;
}

std::uint8_t MbedFrameAssembler::announced(const Open& s) {
  return static_cast<std::uint8_t>((s.time.mag_in_sample ? kMag : 0) | (s.time.baro_in_sample ? kBaro : 0));
}

void MbedFrameAssembler::abandon(Open& s) {
  if (!s.imu_emitted) {
    ++stream_.incomplete;
  } else {
    const std::uint8_t missing = announced(s) & static_cast<std::uint8_t>(~s.have);
    if (missing & kMag) ++stream_.mag_lost;
    if (missing & kBaro) ++stream_.baro_lost;
  }
  s = Open{};
}

void MbedFrameAssembler::store_part(Part part, const can_frame& f, std::int64_t rx_ns, Open& s) {
  s.have |= part;
  switch (part) {
    case kTime:
      decode_sample_time(f.data, f.len, s.time);
      s.t_ns = clock_.map(s.time.time_us, rx_ns);
      break;
    case kGyro: decode_vector(kIdImuGyro, f.data, f.len, s.gyro); break;
    case kAccel: decode_vector(kIdImuAccel, f.data, f.len, s.accel); break;
    case kMag: decode_vector(kIdImuMag, f.data, f.len, s.mag); break;
    case kBaro: decode_baro(f.data, f.len, s.baro); break;
    default: break;
  }
}

void MbedFrameAssembler::on_part(Part part, std::uint16_t counter, const can_frame& f, std::int64_t rx_ns, Output& out) {
  if (have_last_) {
    const int ahead = static_cast<std::int16_t>(static_cast<std::uint16_t>(counter - last_emitted_));
    if (ahead > kResyncGap || ahead < -kResyncGap) {
      resync();
    } else if (ahead <= 0) {
      // Only a magnetometer or barometer frame for the sample just emitted can still be used.
      Open* s = nullptr;
      for (Open& o : open_)
        if (o.used && o.counter == counter) s = &o;
      if ((part == kMag || part == kBaro) && s && s->imu_emitted && !(s->have & part)) {
        store_part(part, f, rx_ns, *s);
        if (part == kMag) emit_mag(*s, out);
        else emit_baro(*s, out);
        if ((s->have & announced(*s)) == announced(*s)) *s = Open{};
      } else if (s && (s->have & part)) {
        ++stream_.duplicates;
      } else {
        ++stream_.out_of_order;
      }
      return;
    }
  }
  Open* s = slot_for(counter);
  if (s->used && (s->have & part)) {
    ++stream_.duplicates;
    return;
  }
  if (!s->used) {
    *s = Open{};
    s->used = true;
    s->counter = counter;
  }
  store_part(part, f, rx_ns, *s);
  try_emit(*s, out);
}

void MbedFrameAssembler::try_emit(Open& s, Output& out) {
  if ((s.have & kImuParts) != kImuParts) return;
  // Older open samples can no longer be emitted in order.
  for (Open& o : open_) {
    if (!o.used || &o == &s || static_cast<std::int16_t>(o.counter - s.counter) > 0) continue;
    abandon(o);
  }
  if (have_last_) {
    const auto gap = static_cast<std::uint16_t>(s.counter - last_emitted_);
    stream_.lost_samples += gap - 1u;
    if (s.counter < last_emitted_) counter32_base_ += 0x10000u;
  }
  have_last_ = true;
  last_emitted_ = s.counter;

  ImuSample imu;
  // Never earlier than the previous record: the estimator needs time order.
  imu.t_ns = std::max(s.t_ns, last_t_ns_);
  last_t_ns_ = imu.t_ns;
  s.t_ns = imu.t_ns;
  // The frames carry floats; records carry doubles.
  imu.gyro_rad_s = {static_cast<double>(s.gyro.x), static_cast<double>(s.gyro.y), static_cast<double>(s.gyro.z)};
  imu.accel_m_s2 = {static_cast<double>(s.accel.x), static_cast<double>(s.accel.y), static_cast<double>(s.accel.z)};
  imu.counter = counter32_base_ + s.counter;
  imu.source_id = source_id_;
  imu.flags = kImuGyroValid | kImuAccelValid;
  if (s.time.gyro_saturated) imu.flags |= kImuGyroSaturated;
  if (s.time.accel_saturated) imu.flags |= kImuAccelSaturated;
  out.records[out.n++] = SensorRecord::of(imu);
  ++stream_.imu_samples;
  s.imu_emitted = true;

  if (s.have & kMag) emit_mag(s, out);
  if (s.have & kBaro) emit_baro(s, out);
  if ((s.have & announced(s)) != announced(s)) return;  // keep it open for the frames still to come
  s = Open{};
}

void MbedFrameAssembler::emit_baro(Open& s, Output& out) {
  BaroSample b;
  b.t_ns = s.t_ns;
  b.pressure_pa = s.baro.pressure_pa;
  b.temperature_degc = static_cast<double>(s.baro.temperature_degc);
  b.counter = counter32_base_ + s.counter;
  b.source_id = source_id_;
  b.flags = kBaroValid;
  out.records[out.n++] = SensorRecord::of(b);
  ++stream_.baro_samples;
}

void MbedFrameAssembler::emit_mag(Open& s, Output& out) {
  MagSample m;
  m.t_ns = s.t_ns;
  m.mag_uT = {static_cast<double>(s.mag.x), static_cast<double>(s.mag.y), static_cast<double>(s.mag.z)};
  m.counter = counter32_base_ + s.counter;
  m.source_id = source_id_;
  m.flags = kMagValid | (s.time.mag_saturated ? kMagSaturated : 0);
  out.records[out.n++] = SensorRecord::of(m);
  ++stream_.mag_samples;
}

void MbedFrameAssembler::on_status(const can_frame& f, std::int64_t rx_ns) {
  MbedStatus st;
  decode_status(f.data, f.len, st);
  ++stream_.status_frames;
  stream_.mbed_tx_dropped += st.tx_dropped;
  stream_.last_status = st;
  stream_.last_status_t_ns = rx_ns;
}

void MbedFrameAssembler::on_error_frame(const can_frame& f) {
  ++bus_.error_frames;
  const canid_t e = f.can_id;
  if (e & CAN_ERR_TX_TIMEOUT) ++bus_.tx_timeouts;
  if (e & CAN_ERR_LOSTARB) ++bus_.lost_arbitration;
  if (e & CAN_ERR_CRTL) {
    const std::uint8_t c = f.data[1];
    if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) ++bus_.controller_overflow;
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      ++bus_.error_warning;
      if (bus_.state < CanBusState::kWarning) bus_.state = CanBusState::kWarning;
    }
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      ++bus_.error_passive;
      if (bus_.state < CanBusState::kPassive) bus_.state = CanBusState::kPassive;
    }
    if (c & CAN_ERR_CRTL_ACTIVE) bus_.state = CanBusState::kActive;
  }
  if (e & CAN_ERR_PROT) ++bus_.protocol_errors;
  if (e & CAN_ERR_TRX) ++bus_.transceiver;
  if (e & CAN_ERR_ACK) ++bus_.no_ack;
  if (e & CAN_ERR_BUSERROR) ++bus_.bus_errors;
  if (e & CAN_ERR_BUSOFF) {
    ++bus_.bus_off;
    bus_.state = CanBusState::kBusOff;
  }
  if (e & CAN_ERR_RESTARTED) {
    ++bus_.restarts;
    bus_.state = CanBusState::kActive;
  }
}

}  // namespace insd::imu_io
