// The I2C transport every chip driver talks through: register reads and writes on one bus.
//
// Drivers never see a file descriptor, so the same driver code runs against the Linux i2c-dev
// transport on the board and against simulated register maps in the tests. The operations are the
// ones SMBus offers (byte-data writes, I2C-block reads of up to 32 bytes), because i2c-stub and
// some bus adapters speak nothing else.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace insd::imu_io {

enum class I2cError : std::uint8_t {
  kOk = 0,
  kNack,         // no acknowledge: device absent, busy or wrong address (ENXIO / EREMOTEIO)
  kIo,           // bus error, arbitration lost, adapter failure (EIO and others)
  kTimeout,      // adapter timed out (ETIMEDOUT)
  kBadArgument,  // request the transport cannot express (block longer than 32 bytes)
};

constexpr std::string_view to_string(I2cError e) {
  switch (e) {
    case I2cError::kOk: return "ok";
    case I2cError::kNack: return "no acknowledge";
    case I2cError::kIo: return "I/O error";
    case I2cError::kTimeout: return "timeout";
    case I2cError::kBadArgument: return "bad argument";
  }
  return "unknown";
}

// Largest block one transfer may read (the SMBus I2C-block limit).
inline constexpr std::size_t kI2cMaxBlock = 32;

class I2cTransport {
 public:
  virtual ~I2cTransport() = default;
  // Write `reg`, then read out.size() bytes (repeated start). The device decides whether the
  // register pointer auto-increments; drivers set any auto-increment bit in `reg` themselves.
  virtual I2cError read_block(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> out) = 0;
  virtual I2cError write_byte(std::uint8_t address, std::uint8_t reg, std::uint8_t value) = 0;
  // One command byte and no data (SMBus "send byte"): what command-set chips such as the MS5611
  // take to reset or start a conversion. A transport that cannot send it answers kBadArgument.
  virtual I2cError write_command(std::uint8_t address, std::uint8_t command) {
    (void)address;
    (void)command;
    return I2cError::kBadArgument;
  }
  // For messages: "/dev/i2c-1".
  virtual std::string_view bus_name() const = 0;

  I2cError read_byte(std::uint8_t address, std::uint8_t reg, std::uint8_t& value) {
    return read_block(address, reg, std::span<std::uint8_t>(&value, 1));
  }
};

}  // namespace insd::imu_io
