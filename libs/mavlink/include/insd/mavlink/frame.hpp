// MAVLink 2 frames (unsigned):
//   0xFD | len | incompat_flags | compat_flags | seq | sysid | compid | msgid (24 bit LE) |
//   payload (len bytes) | CRC-16 (LE)
// The CRC runs over every byte after the magic up to the payload's end, then the message's
// CRC_EXTRA. Trailing zero bytes of the payload are not sent (MAVLink 2 truncation; the
// receiver fills them back with zeros), but the first payload byte always is.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "insd/mavlink/message_def.hpp"

namespace insd::mavlink {

inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::size_t kHeaderLength = 10;  // magic .. msgid
inline constexpr std::size_t kMaxPayloadLength = 255;
inline constexpr std::size_t kMaxFrameLength = kHeaderLength + kMaxPayloadLength + 2;

// A message's payload at full length, filled field by field at the offsets its definition gives.
template <const auto& Def>
class Payload {
 public:
  template <typename T>
  void put(std::size_t offset, T value) {
    static_assert(std::endian::native == std::endian::little, "MAVLink is little-endian; add byte swaps for this target");
    std::memcpy(bytes_.data() + offset, &value, sizeof(T));
  }
  template <typename T, std::size_t N>
  void put(std::size_t offset, const std::array<T, N>& values) {
    for (std::size_t i = 0; i < N; ++i) put(offset + i * sizeof(T), values[i]);
  }
  std::span<const std::uint8_t> bytes() const { return bytes_; }

 private:
  std::array<std::uint8_t, Def.max_payload_length()> bytes_{};
};

struct Address {
  std::uint8_t system_id = 1;
  std::uint8_t component_id = 0;
};

// Writes one frame into `out`; returns its length.
std::size_t encode_frame(std::uint32_t message_id, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                         Address from, std::uint8_t sequence, std::span<std::uint8_t, kMaxFrameLength> out);

template <const auto& Def>
std::size_t encode(const Payload<Def>& payload, Address from, std::uint8_t sequence,
                   std::span<std::uint8_t, kMaxFrameLength> out) {
  static constexpr std::uint8_t kCrcExtra = Def.crc_extra();
  return encode_frame(Def.id, kCrcExtra, payload.bytes(), from, sequence, out);
}

}  // namespace insd::mavlink
