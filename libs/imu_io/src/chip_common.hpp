// Helpers shared by the chip drivers (private to the library).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "insd/imu_io/i2c_transport.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io::detail {

inline constexpr double kStandardGravity_m_s2 = 9.80665;
inline constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

inline std::int16_t be16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[0] << 8) | p[1]));
}
inline std::int16_t le16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[1] << 8) | p[0]));
}

inline std::string where(I2cTransport& bus, std::uint8_t address) {
  return fmt::format("{} address 0x{:02x}", bus.bus_name(), address);
}

inline Status id_mismatch(I2cTransport& bus, std::uint8_t address, std::string_view chip,
                          std::uint8_t reg, unsigned expected, unsigned read) {
  return Status::error(fmt::format("{}: no {} there: register 0x{:02x} reads 0x{:02x}, expected 0x{:02x}",
                                   where(bus, address), chip, reg, read, expected));
}

inline Status bus_failure(I2cTransport& bus, std::uint8_t address, std::string_view chip,
                          std::string_view step, I2cError e) {
  return Status::error(fmt::format("{}: {} {} failed: {}", where(bus, address), chip, step, to_string(e)));
}

// Configuration writes happen once at start (and after a re-probe): a few quick retries absorb a
// transient NACK without making the caller handle it.
inline I2cError write_reg(I2cTransport& bus, std::uint8_t address, std::uint8_t reg, std::uint8_t value) {
  I2cError e = I2cError::kOk;
  for (int attempt = 0; attempt < 3; ++attempt) {
    e = bus.write_byte(address, reg, value);
    if (e == I2cError::kOk) return e;
    std::this_thread::sleep_for(std::chrono::microseconds(200 << attempt));
  }
  return e;
}

inline I2cError read_reg(I2cTransport& bus, std::uint8_t address, std::uint8_t reg, std::uint8_t& value) {
  I2cError e = I2cError::kOk;
  for (int attempt = 0; attempt < 3; ++attempt) {
    e = bus.read_byte(address, reg, value);
    if (e == I2cError::kOk) return e;
    std::this_thread::sleep_for(std::chrono::microseconds(200 << attempt));
  }
  return e;
}

// One register write of a chip's configuration sequence.
struct RegisterWrite {
  std::uint8_t reg;
  std::uint8_t value;
};

// Writes a configuration sequence in data-sheet order; the first write that fails (after
// write_reg's retries) stops it, and the error names the chip and the register.
inline Status write_sequence(I2cTransport& bus, std::uint8_t address, std::string_view chip,
                             std::span<const RegisterWrite> writes) {
  for (const RegisterWrite& w : writes)
    if (I2cError e = write_reg(bus, address, w.reg, w.value); e != I2cError::kOk)
      return bus_failure(bus, address, chip, fmt::format("write of register 0x{:02x}", w.reg), e);
  return Status::ok();
}

// Reads a status register and tests its data-ready bit. One attempt: the sampler retries.
inline I2cError read_ready_bit(I2cTransport& bus, std::uint8_t address, std::uint8_t status_reg,
                               std::uint8_t ready_mask, bool& ready) {
  std::uint8_t status = 0;
  const I2cError e = bus.read_byte(address, status_reg, status);
  ready = e == I2cError::kOk && (status & ready_mask) != 0;
  return e;
}

// Index of the smallest option >= wanted (the tightest range that still holds the signal);
// -1 when wanted exceeds them all. wanted <= 0 picks `fallback`.
template <std::size_t N>
int pick_at_least(double wanted, const double (&options)[N], int fallback) {
  if (wanted <= 0.0) return fallback;
  for (std::size_t i = 0; i < N; ++i)
    if (options[i] >= wanted * (1.0 - 1e-9)) return static_cast<int>(i);
  return -1;
}

// Index of the option closest to wanted in log scale (rates and bandwidths are geometric series).
template <std::size_t N>
int pick_nearest(double wanted, const double (&options)[N]) {
  int best = 0;
  double best_err = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < N; ++i) {
    const double err = std::fabs(std::log(options[i] / wanted));
    if (err < best_err) { best_err = err; best = static_cast<int>(i); }
  }
  return best;
}

// The widest bandwidth not above `limit_hz` (anti-aliasing); the narrowest if none qualifies.
template <std::size_t N>
int pick_bandwidth_below(double limit_hz, const double (&bandwidths)[N]) {
  int best = -1;
  for (std::size_t i = 0; i < N; ++i)
    if (bandwidths[i] <= limit_hz && (best < 0 || bandwidths[i] > bandwidths[best])) best = static_cast<int>(i);
  if (best >= 0) return best;
  for (std::size_t i = 0; i < N; ++i)
    if (best < 0 || bandwidths[i] < bandwidths[best]) best = static_cast<int>(i);
  return best;
}

inline bool at_limit(std::int32_t raw, std::int32_t limit) { return raw >= limit || raw <= -limit; }

// Converts three axes of raw counts, `stride` bytes apart, to SI units. `decode` turns the bytes
// of one axis into signed counts (byte order and justification are the chip's). Returns true
// when any axis sits at +-limit: a saturated axis must not be trusted by the estimator.
template <class Decode>
bool axes_to_si(const std::uint8_t* raw, Decode decode, std::int32_t limit, double si_per_count,
                Vec3& out, int stride = 2) {
  bool saturated = false;
  for (int i = 0; i < 3; ++i) {
    const std::int32_t counts = decode(raw + stride * i);
    saturated |= at_limit(counts, limit);
    out[static_cast<std::size_t>(i)] = counts * si_per_count;
  }
  return saturated;
}

// A probe by identity register: the read (with read_reg's retries) and the comparison.
inline Status expect_id(I2cTransport& bus, std::uint8_t address, std::string_view chip, std::uint8_t reg,
                        std::uint8_t expected) {
  std::uint8_t id = 0;
  if (I2cError e = read_reg(bus, address, reg, id); e != I2cError::kOk) return bus_failure(bus, address, chip, "chip id read", e);
  if (id != expected) return id_mismatch(bus, address, chip, reg, expected, id);
  return Status::ok();
}

}  // namespace insd::imu_io::detail
