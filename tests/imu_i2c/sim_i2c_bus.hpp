// A simulated I2C bus of register-map devices behind the same I2cTransport the drivers use.
//
// Each SimDevice holds 256 registers and models what the datasheets say about its register
// pointer (auto-increment always, or only with the sub-address MSB set), read side effects
// (data-ready bits cleared by reading), and faults: NACK the next n transfers, or stop answering.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "insd/imu_io/i2c_transport.hpp"

namespace insd::test {

using imu_io::I2cError;

class SimDevice {
 public:
  virtual ~SimDevice() = default;
  std::uint8_t regs[256] = {};
  int nack_next = 0;          // NACK this many transfers, then answer again
  int io_error_next = 0;      // fail this many transfers with an I/O error
  bool dead = false;          // NACK everything (unplugged, browned out)
  std::vector<std::pair<std::uint8_t, std::uint8_t>> writes;  // every register write, in order
  std::uint64_t reads = 0;
  std::function<void()> before_transfer;  // e.g. a free-running chip converting a new sample

  virtual bool reachable() const { return !dead; }
  // Resolves a sub-address: the register to start at and whether the pointer auto-increments.
  virtual std::pair<std::uint8_t, bool> start(std::uint8_t sub_address) const { return {sub_address, true}; }
  virtual std::uint8_t read_reg(std::uint8_t reg) { return regs[reg]; }
  virtual void after_block_read(std::uint8_t /*first*/, std::size_t /*n*/) {}
  virtual void write_reg(std::uint8_t reg, std::uint8_t value) { regs[reg] = value; }
  // A lone command byte (SMBus send byte), for command-set chips.
  virtual void command(std::uint8_t cmd) { commands.push_back(cmd); }
  std::vector<std::uint8_t> commands;

  std::uint8_t last_write_to(std::uint8_t reg) const {
    for (auto it = writes.rbegin(); it != writes.rend(); ++it)
      if (it->first == reg) return it->second;
    return 0xFF;
  }
};

class SimI2cBus final : public imu_io::I2cTransport {
 public:
  void attach(std::uint8_t address, SimDevice& device) { devices_[address] = &device; }

  I2cError read_block(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> out) override {
    ++transfers;
    SimDevice* d = find(address);
    if (I2cError e = fault(d); e != I2cError::kOk) return e;
    if (out.size() > imu_io::kI2cMaxBlock) return I2cError::kBadArgument;
    auto [r, increment] = d->start(reg);
    const std::uint8_t first = r;
    for (auto& byte : out) {
      byte = d->read_reg(r);
      if (increment) r = static_cast<std::uint8_t>(r + 1);
    }
    ++d->reads;
    d->after_block_read(first, out.size());
    return I2cError::kOk;
  }

  I2cError write_byte(std::uint8_t address, std::uint8_t reg, std::uint8_t value) override {
    ++transfers;
    SimDevice* d = find(address);
    if (I2cError e = fault(d); e != I2cError::kOk) return e;
    const std::uint8_t r = d->start(reg).first;
    d->writes.emplace_back(r, value);
    d->write_reg(r, value);
    return I2cError::kOk;
  }

  I2cError write_command(std::uint8_t address, std::uint8_t cmd) override {
    ++transfers;
    SimDevice* d = find(address);
    if (I2cError e = fault(d); e != I2cError::kOk) return e;
    d->command(cmd);
    return I2cError::kOk;
  }

  std::string_view bus_name() const override { return "/dev/sim-i2c-7"; }
  std::uint64_t transfers = 0;

 private:
  SimDevice* find(std::uint8_t address) {
    auto it = devices_.find(address);
    return it == devices_.end() ? nullptr : it->second;
  }
  static I2cError fault(SimDevice* d) {
    if (d && d->before_transfer) d->before_transfer();
    if (!d || !d->reachable()) return I2cError::kNack;
    if (d->nack_next > 0) { --d->nack_next; return I2cError::kNack; }
    if (d->io_error_next > 0) { --d->io_error_next; return I2cError::kIo; }
    return I2cError::kOk;
  }
  std::map<std::uint8_t, SimDevice*> devices_;
};

}  // namespace insd::test
