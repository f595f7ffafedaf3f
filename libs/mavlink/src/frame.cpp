#include "insd/mavlink/frame.hpp"

#include "insd/mavlink/x25_crc.hpp"

namespace insd::mavlink {

std::size_t encode_frame(std::uint32_t message_id, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                         Address from, std::uint8_t sequence, std::span<std::uint8_t, kMaxFrameLength> out) {
  std::size_t length = payload.size() < kMaxPayloadLength ? payload.size() : kMaxPayloadLength;
  while (length > 1 && payload[length - 1] == 0) --length;  // truncation keeps the first byte
  out[0] = kMagicV2;
  out[1] = static_cast<std::uint8_t>(length);
  out[2] = 0;  // incompat_flags: not signed
  out[3] = 0;  // compat_flags
  out[4] = sequence;
  out[5] = from.system_id;
  out[6] = from.component_id;
  out[7] = static_cast<std::uint8_t>(message_id & 0xFFu);
  out[8] = static_cast<std::uint8_t>((message_id >> 8) & 0xFFu);
  out[9] = static_cast<std::uint8_t>((message_id >> 16) & 0xFFu);
  for (std::size_t i = 0; i < length; ++i) out[kHeaderLength + i] = payload[i];
  X25Crc crc;
  crc.add(std::span<const std::uint8_t>(out.data() + 1, kHeaderLength - 1 + length));
  crc.add(crc_extra);
  out[kHeaderLength + length] = static_cast<std::uint8_t>(crc.value() & 0xFFu);
  out[kHeaderLength + length + 1] = static_cast<std::uint8_t>(crc.value() >> 8);
  return kHeaderLength + length + 2;
}

}  // namespace insd::mavlink
