// What the IMU chip drivers of this library share (private to it): the chip's name and roles,
// its identity register, the address configure() was given, the settings it applied, and a
// data-ready bit in one status register. A driver supplies its ChipTraits, configure() and read();
// one whose identity is not a fixed register value overrides probe().
#pragma once

#include <cstdint>
#include <string_view>

#include "chip_common.hpp"
#include "insd/imu_io/imu_chip.hpp"

namespace insd::imu_io::detail {

struct ChipTraits {
  std::string_view name = {};
  std::uint8_t roles = 0;            // ChipRole bits
  std::uint8_t default_address = 0;  // until configure()
  std::uint8_t id_reg = 0;           // the identity register, which reads `id` under `id_mask`
  std::string_view id_read = {};     // how an error names its read ("WHO_AM_I read")
  std::uint8_t id = 0;
  std::uint8_t id_mask = 0xFF;
  std::uint8_t status_reg = 0;       // the status register and its data-ready bit(s)
  std::uint8_t ready_mask = 0;
};

class ChipDriver : public ImuChip {
 public:
  explicit ChipDriver(const ChipTraits& traits) : traits_(traits), address_(traits.default_address) {}

  std::string_view name() const final { return traits_.name; }
  std::uint8_t roles() const final { return traits_.roles; }

  Status probe(I2cTransport& bus, std::uint8_t address) override {
    std::uint8_t id = 0;
    if (I2cError e = read_reg(bus, address, traits_.id_reg, id); e != I2cError::kOk)
      return bus_failure(bus, address, name(), traits_.id_read, e);
    if ((id & traits_.id_mask) != traits_.id) return id_mismatch(bus, address, name(), traits_.id_reg, traits_.id, id);
    return Status::ok();
  }

  // Where configure() starts: the chip is at s.address from now on, and what was asked stands as
  // applied until the driver narrows it to what the chip offers.
  Status configure(I2cTransport& bus, const ChipSettings& s) final {
    address_ = s.address;
    applied_ = s;
    return configure_chip(bus, s);
  }

  I2cError data_ready(I2cTransport& bus, bool& ready) final {
    return read_ready_bit(bus, address_, traits_.status_reg, traits_.ready_mask, ready);
  }

  ChipSettings applied() const final { return applied_; }

 protected:
  // The chip's own configuration: ranges, rate and filter into its registers and into applied_.
  virtual Status configure_chip(I2cTransport& bus, const ChipSettings& s) = 0;

  ChipTraits traits_;
  std::uint8_t address_;
  ChipSettings applied_{};
};

}  // namespace insd::imu_io::detail
