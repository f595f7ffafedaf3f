// The I2C IMU acquisition core: a set of chips on one bus turned into ImuSample/MagSample records.
//
// One tick = one sample period. The gyro and accelerometer chips are polled for data-ready until
// all have a new sample or the tick's deadline passes; the sample is stamped with CLOCK_MONOTONIC
// just before the burst reads. A NACK or I/O error is retried with exponential backoff; a device
// failing for `stale_after_ticks` ticks in a row is declared stale and re-probed (WHO_AM_I, then
// configure) every `reprobe_ticks`. While the gyro or accelerometer is stale no ImuSample is made:
// the gap shows in the counter, which advances once per tick whether or not a sample was made.
// Everything is counted in I2cSourceStats. Runs on the source's own thread; no locks.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "insd/imu_io/axis_map.hpp"
#include "insd/imu_io/baro_chip.hpp"
#include "insd/imu_io/i2c_transport.hpp"
#include "insd/imu_io/imu_chip.hpp"
#include "insd/imu_io/monotonic_clock.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {

struct DeviceSpec {
  std::string chip;
  std::uint8_t roles = 0;  // ChipRole bits this device supplies to the source
  ChipSettings settings;
  AxisMap axes;
};

// An optional barometer on the same bus. It paces itself (baro_chip.hpp): each tick polls it
// once after the IMU's burst reads, and it fails, goes stale and is re-probed like the others.
struct BaroSpec {
  std::string chip;
  BaroSettings settings;
};

struct SamplerTiming {
  double rate_hz = 100.0;
  int max_retries = 3;                   // per transfer, after the first attempt
  std::int64_t retry_backoff_ns = 100'000;  // doubled at each retry
  std::uint32_t stale_after_ticks = 10;  // consecutive failed ticks before a device is stale
  std::uint32_t reprobe_ticks = 100;     // ticks between re-probes of a stale device
};

struct I2cSourceStats {
  std::uint64_t ticks = 0;
  std::uint64_t imu_samples = 0;
  std::uint64_t mag_samples = 0;
  std::uint64_t baro_samples = 0;
  std::uint64_t missed = 0;          // ticks without an ImuSample (not ready, failed, stale, overrun)
  std::uint64_t not_ready = 0;       // data-ready never came within the tick
  std::uint64_t overruns = 0;        // whole periods skipped because the thread woke too late
  std::uint64_t retries = 0;         // transfers repeated after a NACK / I/O error
  std::uint64_t failures = 0;        // transfers that failed after every retry
  std::uint64_t stale_events = 0;    // devices declared stale
  std::uint64_t reprobes = 0;
  std::uint64_t recoveries = 0;      // stale devices that answered a re-probe
  std::uint64_t saturated = 0;       // samples with a saturated axis
  double mean_interval_ns = 0.0;     // smoothed interval between samples, per counter step
  double drift_ppm = 0.0;            // (mean interval / nominal period - 1) * 1e6
};

class I2cImuSampler {
 public:
  struct Output {
    bool has_imu = false;
    ImuSample imu{};
    bool has_mag = false;
    MagSample mag{};
    bool has_baro = false;
    BaroSample baro{};
  };

  // Creates, probes and configures every device. Fails (naming the device) if any does not answer
  // as its datasheet says: a wrong wiring should stop the service at start, not run degraded.
  Status open(I2cTransport& bus, std::vector<DeviceSpec> devices, const SamplerTiming& timing);
  // After open(): adds the barometer (probed and configured now, with the same fail-at-start rule).
  Status open_baro(const BaroSpec& spec);

  // One sample period; polls data-ready until deadline_ns (CLOCK_MONOTONIC).
  Output tick(std::int64_t deadline_ns);
  // The pacing loop woke `periods` too late: count them as missed samples.
  void skip(std::uint64_t periods);

  const I2cSourceStats& stats() const { return stats_; }
  bool stale(std::size_t device) const { return devices_.at(device).stale; }
  const ChipSettings& applied(std::size_t device) const { return devices_.at(device).applied; }
  std::size_t device_count() const { return devices_.size(); }
  bool has_baro() const { return baro_ != nullptr; }
  bool baro_stale() const { return baro_ && baro_->stale; }
  BaroSettings baro_applied() const { return baro_ ? baro_->chip->applied() : BaroSettings{}; }

 private:
  struct Device {
    DeviceSpec spec;
    std::unique_ptr<ImuChip> chip;
    ChipSettings applied;
    bool stale = false;
    // Seen ready but not read yet: some chips clear data-ready when the status is read, so the
    // flag must outlive a tick in which another chip was not ready.
    bool ready_latched = false;
    std::uint32_t consecutive_failures = 0;
    std::uint64_t next_reprobe_tick = 0;
  };

  struct BaroDevice {
    BaroSpec spec;
    std::unique_ptr<BaroChip> chip;
    bool stale = false;
    std::uint32_t consecutive_failures = 0;
    std::uint64_t next_reprobe_tick = 0;
  };

  template <typename F> I2cError with_retry(F&& transfer);
  // For a Device or the BaroDevice: the same failure counting, stale rule and re-probe.
  template <typename D> void note_result(D& d, I2cError e);
  template <typename D> void try_reprobe(D& d);
  void poll_baro(Output& out);

  I2cTransport* bus_ = nullptr;
  std::vector<Device> devices_;
  std::unique_ptr<BaroDevice> baro_;
  std::uint32_t baro_counter_ = 0;
  SamplerTiming timing_;
  I2cSourceStats stats_;
  std::uint32_t counter_ = 0;
  std::uint32_t mag_counter_ = 0;
  std::int64_t last_sample_t_ns_ = 0;
  std::uint32_t last_sample_counter_ = 0;
  int gyro_device_ = -1, accel_device_ = -1, mag_device_ = -1;
};

}  // namespace insd::imu_io
