// The Linux i2c-dev transport (/dev/i2c-N): the only code that touches the real bus.
//
// Two transfer styles, chosen in the config:
//   - kSmbus: I2C_SLAVE + I2C_SMBUS ioctls (I2C-block read, byte-data write). Works on every
//     adapter including i2c-stub, limited to 32-byte blocks.
//   - kRdwr: I2C_RDWR with a write message and a read message joined by a repeated start, so a
//     burst read is one bus transaction (preferred on real adapters).
#pragma once

#include <cstdint>
#include <string>

#include "insd/imu_io/i2c_transport.hpp"

namespace insd::imu_io {

enum class I2cMode : std::uint8_t { kSmbus, kRdwr };

class LinuxI2cTransport final : public I2cTransport {
 public:
  LinuxI2cTransport() = default;
  ~LinuxI2cTransport() override;
  LinuxI2cTransport(const LinuxI2cTransport&) = delete;
  LinuxI2cTransport& operator=(const LinuxI2cTransport&) = delete;

  // Opens the device node; on failure returns false and `error` says why (errno text).
  bool open(const std::string& device, I2cMode mode, std::string& error);
  void close();

  I2cError read_block(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> out) override;
  I2cError write_byte(std::uint8_t address, std::uint8_t reg, std::uint8_t value) override;
  I2cError write_command(std::uint8_t address, std::uint8_t command) override;
  std::string_view bus_name() const override { return device_; }

 private:
  I2cError select(std::uint8_t address);

  int fd_ = -1;
  int selected_address_ = -1;  // I2C_SLAVE is sticky per fd: only re-issue it on a change
  I2cMode mode_ = I2cMode::kSmbus;
  std::string device_;
};

}  // namespace insd::imu_io
