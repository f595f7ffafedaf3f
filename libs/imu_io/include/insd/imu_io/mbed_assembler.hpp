// Assembles the mbed's CAN frames into ImuSample, MagSample and BaroSample records.
//
// The IMU_TIME, IMU_GYRO and IMU_ACCEL frames of one sample (same 16-bit counter) make one
// ImuSample; an IMU_MAG or IMU_BARO frame with that counter, announced by IMU_TIME, makes a
// MagSample or BaroSample at the same time (its counter is the IMU sample's, as for the mag). Frames may arrive in any order within a sample; a few samples may be open at once.
// The rules that keep it from merging wrongly:
//   - a sample is emitted as soon as its three frames are there; every older open sample is then
//     abandoned (counted incomplete): records leave in counter order, hence in time order;
//   - a frame whose counter is not newer than the last emitted sample is out of order: dropped;
//   - a second frame of the same kind for an open sample is a duplicate: dropped;
//   - a counter jump of more than kResyncGap means the mbed restarted: everything open is dropped;
//   - counter gaps between emitted samples are counted as lost samples.
// Error frames (CAN_ERR_FLAG) are classified into bus state counters; MBED_STATUS is decoded.
// No allocation, no locks: a fixed table of open samples.
#pragma once

#include <linux/can.h>

#include <cstdint>

#include "can/insd_mbed_protocol.hpp"
#include "insd/imu_io/mbed_clock.hpp"
#include "insd/records.hpp"

namespace insd::imu_io {

enum class CanBusState : std::uint8_t { kActive, kWarning, kPassive, kBusOff };

struct CanBusStats {
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t error_warning = 0;
  std::uint64_t controller_overflow = 0;  // RX/TX buffer overflow in the controller
  std::uint64_t protocol_errors = 0;      // bit, stuff, form errors
  std::uint64_t no_ack = 0;
  std::uint64_t lost_arbitration = 0;
  std::uint64_t tx_timeouts = 0;
  std::uint64_t transceiver = 0;
  std::uint64_t bus_errors = 0;
  std::uint64_t restarts = 0;
  CanBusState state = CanBusState::kActive;
};

struct MbedStreamStats {
  std::uint64_t frames = 0;
  std::uint64_t imu_samples = 0;
  std::uint64_t mag_samples = 0;
  std::uint64_t lost_samples = 0;      // counter values never emitted
  std::uint64_t incomplete = 0;        // of those, samples abandoned with some frames received
  std::uint64_t mag_lost = 0;          // announced magnetometer frames that never came in time
  std::uint64_t baro_samples = 0;
  std::uint64_t baro_lost = 0;         // announced barometer frames that never came in time
  std::uint64_t out_of_order = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t malformed = 0;         // wrong DLC, remote requests, extended ids on our ids
  std::uint64_t unknown_ids = 0;
  std::uint64_t status_frames = 0;
  std::uint64_t mbed_tx_dropped = 0;   // summed from MBED_STATUS
  insd_mbed::MbedStatus last_status{};
  std::int64_t last_status_t_ns = 0;
};

class MbedFrameAssembler {
 public:
  static constexpr int kOpenSamples = 8;
  static constexpr int kResyncGap = 1000;
  static constexpr int kMaxOutput = 4;

  struct Output {
    int n = 0;
    SensorRecord records[kMaxOutput];
  };

  // Consumes one frame received at rx_ns; appends any finished records to `out` (cleared first).
  void on_frame(const can_frame& frame, std::int64_t rx_ns, Output& out);

  const MbedStreamStats& stream() const { return stream_; }
  const CanBusStats& bus() const { return bus_; }
  const MbedClockMapper& clock() const { return clock_; }
  void set_source_id(std::uint16_t id) { source_id_ = id; }

 private:
  enum Part : std::uint8_t { kTime = 1, kGyro = 2, kAccel = 4, kMag = 8, kBaro = 16, kImuParts = kTime | kGyro | kAccel };
  struct Open {
    bool used = false;
    bool imu_emitted = false;
    std::uint16_t counter = 0;
    std::uint8_t have = 0;
    insd_mbed::SampleTime time{};
    insd_mbed::Vector3 gyro{}, accel{}, mag{};
    insd_mbed::Baro baro{};
    std::int64_t t_ns = 0;  // mapped sample time, known once IMU_TIME arrived
  };

  void on_error_frame(const can_frame& f);
  void on_status(const can_frame& f, std::int64_t rx_ns);
  void on_part(Part part, std::uint16_t counter, const can_frame& f, std::int64_t rx_ns, Output& out);
  Open* slot_for(std::uint16_t counter);
  void try_emit(Open& s, Output& out);
  void emit_mag(Open& s, Output& out);
  void emit_baro(Open& s, Output& out);
  // The parts IMU_TIME said follow the IMU frames (magnetometer, barometer).
  static std::uint8_t announced(const Open& s);
  // A sample given up on: counted as incomplete, or by the announced part that never came.
  void abandon(Open& s);
  void store_part(Part part, const can_frame& f, std::int64_t rx_ns, Open& s);
  void resync();

  Open open_[kOpenSamples]{};
  bool have_last_ = false;
  std::uint16_t last_emitted_ = 0;
  std::uint32_t counter32_base_ = 0;  // unwrapped high bits of the 16-bit counter
  std::int64_t last_t_ns_ = 0;
  std::uint16_t source_id_ = 0;
  MbedClockMapper clock_;
  MbedStreamStats stream_;
  CanBusStats bus_;
};

}  // namespace insd::imu_io
