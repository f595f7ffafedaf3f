// libFuzzer entry for the mbed CAN protocol decoder and frame assembly, fed raw frames as a
// SocketCAN socket would deliver them (any identifier, flags, length and payload, at any receive
// time). The input is a sequence of 13-byte records:
//   [0]      identifier selector: < 0xC0 picks one of the protocol's ids (so frames of the same
//            sample meet often), else the next 4 bytes are a raw can_id with flags
//   [1]      length (DLC), any value 0..255 as a broken driver might report
//   [2..9]   payload
//   [10..12] receive-time step in microseconds (little-endian, 24 bits), or a step back when
//            the top bit is set
// Records must come out in time order, no more than the assembler's output can hold.
#include <linux/can.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "can/insd_mbed_protocol.hpp"
#include "can_checks.hpp"
#include "insd/imu_io/mbed_assembler.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static constexpr std::array<std::uint32_t, 6> kIds{insd_mbed::kIdImuTime,  insd_mbed::kIdImuGyro,
                                                     insd_mbed::kIdImuAccel, insd_mbed::kIdImuMag,
                                                     insd_mbed::kIdMbedStatus, 0x7FF};
  constexpr std::size_t kRecord = 13;
  insd::imu_io::MbedFrameAssembler assembler;
  insd::imu_io::MbedFrameAssembler::Output out;
  insd::fuzz::RecordOrderCheck order;
  std::int64_t rx_ns = 1'000'000'000;
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    const std::uint8_t* r = data + at;
    can_frame f{};
    if (r[0] < 0xC0) {
      f.can_id = kIds[r[0] % kIds.size()];
    } else {
      std::memcpy(&f.can_id, r + 2, sizeof f.can_id);  // raw id and flags, error frames included
    }
    f.len = r[1];
    std::memcpy(f.data, r + 2, sizeof f.data);
    const std::uint32_t step = r[10] | (r[11] << 8) | ((r[12] & 0x7F) << 16);
    rx_ns += (r[12] & 0x80) ? -static_cast<std::int64_t>(step) * 1000 : static_cast<std::int64_t>(step) * 1000;
    assembler.on_frame(f, rx_ns, out);
    if (out.n < 0 || out.n > insd::imu_io::MbedFrameAssembler::kMaxOutput) std::abort();
    for (int i = 0; i < out.n; ++i) order(out.records[i]);
  }
  const auto& s = assembler.stream();
  if (s.imu_samples > s.frames || s.mag_samples > s.frames) std::abort();
  return 0;
}
