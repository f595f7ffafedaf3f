#include "insd/imu_io/linux_i2c.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace insd::imu_io {
namespace {

I2cError from_errno(int e) {
  switch (e) {
    case ENXIO:      // i2c core: address not acknowledged
    case EREMOTEIO:  // many adapters report a NACK this way
    case ENODEV:     // i2c-stub (and some SMBus adapters) answer an absent address so
      return I2cError::kNack;
    case ETIMEDOUT:
      return I2cError::kTimeout;
    default:
      return I2cError::kIo;
  }
}

// One I2C_RDWR transfer of `n` messages (a repeated start between them, no address to select).
I2cError rdwr(int fd, i2c_msg* msgs, std::uint32_t n) {
  i2c_rdwr_ioctl_data xfer{.msgs = msgs, .nmsgs = n};
  return ::ioctl(fd, I2C_RDWR, &xfer) < 0 ? from_errno(errno) : I2cError::kOk;
}

// One SMBus transaction with the address select() set.
I2cError smbus(int fd, std::uint8_t read_write, std::uint8_t command, std::uint32_t size, i2c_smbus_data* data) {
  i2c_smbus_ioctl_data args{.read_write = read_write, .command = command, .size = size, .data = data};
  return ::ioctl(fd, I2C_SMBUS, &args) < 0 ? from_errno(errno) : I2cError::kOk;
}

}  // namespace

LinuxI2cTransport::~LinuxI2cTransport() { close(); }

bool LinuxI2cTransport::open(const std::string& device, I2cMode mode, std::string& error) {
  close();
  fd_ = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    error = device + ": " + std::strerror(errno);
    return false;
  }
  device_ = device;
  mode_ = mode;
  selected_address_ = -1;
  return true;
}

void LinuxI2cTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

I2cError LinuxI2cTransport::select(std::uint8_t address) {
  if (selected_address_ == address) return I2cError::kOk;
  if (::ioctl(fd_, I2C_SLAVE, static_cast<unsigned long>(address)) < 0) return from_errno(errno);
  selected_address_ = address;
  return I2cError::kOk;
}

I2cError LinuxI2cTransport::read_block(std::uint8_t address, std::uint8_t reg,
                                       std::span<std::uint8_t> out) {
  if (fd_ < 0) return I2cError::kIo;
  if (out.empty() || out.size() > kI2cMaxBlock) return I2cError::kBadArgument;
  if (mode_ == I2cMode::kRdwr) {
    std::uint8_t reg_byte = reg;
    i2c_msg msgs[2] = {
        {.addr = address, .flags = 0, .len = 1, .buf = &reg_byte},
        {.addr = address, .flags = I2C_M_RD, .len = static_cast<__u16>(out.size()), .buf = out.data()},
    };
    return rdwr(fd_, msgs, 2);
  }
  if (I2cError e = select(address); e != I2cError::kOk) return e;
  i2c_smbus_data data{};
  data.block[0] = static_cast<__u8>(out.size());  // I2C-block read: requested length in block[0]
  if (I2cError e = smbus(fd_, I2C_SMBUS_READ, reg, I2C_SMBUS_I2C_BLOCK_DATA, &data); e != I2cError::kOk) return e;
  if (data.block[0] < out.size()) return I2cError::kIo;  // short read
  std::memcpy(out.data(), &data.block[1], out.size());
  return I2cError::kOk;
}

I2cError LinuxI2cTransport::write_byte(std::uint8_t address, std::uint8_t reg, std::uint8_t value) {
  if (fd_ < 0) return I2cError::kIo;
  if (mode_ == I2cMode::kRdwr) {
    std::uint8_t buf[2] = {reg, value};
    i2c_msg msg{.addr = address, .flags = 0, .len = 2, .buf = buf};
    return rdwr(fd_, &msg, 1);
  }
  if (I2cError e = select(address); e != I2cError::kOk) return e;
  i2c_smbus_data data{};
  data.byte = value;
  return smbus(fd_, I2C_SMBUS_WRITE, reg, I2C_SMBUS_BYTE_DATA, &data);
}

I2cError LinuxI2cTransport::write_command(std::uint8_t address, std::uint8_t command) {
  if (fd_ < 0) return I2cError::kIo;
  if (mode_ == I2cMode::kRdwr) {
    std::uint8_t byte = command;
    i2c_msg msg{.addr = address, .flags = 0, .len = 1, .buf = &byte};
    return rdwr(fd_, &msg, 1);
  }
  if (I2cError e = select(address); e != I2cError::kOk) return e;
  // SMBus send byte: the command travels in the `command` field, no data block.
  return smbus(fd_, I2C_SMBUS_WRITE, command, I2C_SMBUS_BYTE, nullptr);
}

}  // namespace insd::imu_io
