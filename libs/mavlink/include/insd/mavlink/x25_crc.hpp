// The CRC MAVLink uses (X.25 / CRC-16/MCRF4XX: polynomial 0x1021 reflected, initial 0xFFFF, no
// final XOR), byte by byte. constexpr, so CRC_EXTRA is computed at compile time.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace insd::mavlink {

class X25Crc {
 public:
  constexpr void add(std::uint8_t byte) {
    std::uint8_t t = static_cast<std::uint8_t>(byte ^ (crc_ & 0xFFu));
    t = static_cast<std::uint8_t>(t ^ (t << 4));
    crc_ = static_cast<std::uint16_t>((crc_ >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
  }
  constexpr void add(char c) { add(static_cast<std::uint8_t>(c)); }
  constexpr void add(std::string_view s) {
    for (char c : s) add(c);
  }
  constexpr void add(std::span<const std::uint8_t> bytes) {
    for (std::uint8_t b : bytes) add(b);
  }
  constexpr std::uint16_t value() const { return crc_; }

 private:
  std::uint16_t crc_ = 0xFFFF;
};

}  // namespace insd::mavlink
