#include "insd/imu_io/i2c_sampler.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace insd::imu_io {

Status I2cImuSampler::open(I2cTransport& bus, std::vector<DeviceSpec> devices, const SamplerTiming& timing) {
  bus_ = &bus;
  timing_ = timing;
  devices_.clear();
  baro_.reset();
  stats_ = {};
  for (std::size_t i = 0; i < devices.size(); ++i) {
    Device d;
    d.spec = std::move(devices[i]);
    d.chip = make_chip(d.spec.chip);
    if (!d.chip) return Status::error("unknown chip '" + d.spec.chip + "'");
    if (Status s = d.chip->probe(bus, d.spec.settings.address); !s) return s;
    if (Status s = d.chip->configure(bus, d.spec.settings); !s) return s;
    d.applied = d.chip->applied();
    const int index = static_cast<int>(i);
    if (d.spec.roles & kRoleGyro) gyro_device_ = index;
    if (d.spec.roles & kRoleAccel) accel_device_ = index;
    if (d.spec.roles & kRoleMag) mag_device_ = index;
    devices_.push_back(std::move(d));
  }
  if (gyro_device_ < 0 || accel_device_ < 0) return Status::error("an I2C IMU source needs a gyro and an accelerometer device");
  return Status::ok();
}

Status I2cImuSampler::open_baro(const BaroSpec& spec) {
  auto d = std::make_unique<BaroDevice>();
  d->spec = spec;
  d->chip = make_baro_chip(spec.chip);
  if (!d->chip) return Status::error("unknown barometer '" + spec.chip + "'");
  if (Status s = d->chip->probe(*bus_, spec.settings.address); !s) return s;
  if (Status s = d->chip->configure(*bus_, spec.settings); !s) return s;
  baro_ = std::move(d);
  return Status::ok();
}

template <typename F>
I2cError I2cImuSampler::with_retry(F&& transfer) {
  I2cError e = transfer();
  for (int attempt = 0; e != I2cError::kOk && attempt < timing_.max_retries; ++attempt) {
    ++stats_.retries;
    sleep_for_ns(timing_.retry_backoff_ns << attempt);
    e = transfer();
  }
  if (e != I2cError::kOk) ++stats_.failures;
  return e;
}

template <typename D>
void I2cImuSampler::note_result(D& d, I2cError e) {
  if (e == I2cError::kOk) {
    d.consecutive_failures = 0;
    return;
  }
  if (d.stale || ++d.consecutive_failures < timing_.stale_after_ticks) return;
  d.stale = true;
  if constexpr (requires { d.ready_latched; }) d.ready_latched = false;
  d.next_reprobe_tick = stats_.ticks + timing_.reprobe_ticks;
  ++stats_.stale_events;
  spdlog::warn("imu_i2c: {} at {} address 0x{:02x} stopped answering ({}); re-probing every {} samples",
               d.spec.chip, bus_->bus_name(), d.spec.settings.address, to_string(e), timing_.reprobe_ticks);
}

template <typename D>
void I2cImuSampler::try_reprobe(D& d) {
  if (stats_.ticks < d.next_reprobe_tick) return;
  ++stats_.reprobes;
  d.next_reprobe_tick = stats_.ticks + timing_.reprobe_ticks;
  if (!d.chip->probe(*bus_, d.spec.settings.address)) return;
  if (!d.chip->configure(*bus_, d.spec.settings)) return;
  d.stale = false;
  d.consecutive_failures = 0;
  ++stats_.recoveries;
  spdlog::info("imu_i2c: {} at {} address 0x{:02x} answers again", d.spec.chip, bus_->bus_name(), d.spec.settings.address);
}

void I2cImuSampler::skip(std::uint64_t periods) {
  stats_.overruns += periods;
  stats_.missed += periods;
  stats_.ticks += periods;
  counter_ += static_cast<std::uint32_t>(periods);
}

I2cImuSampler::Output I2cImuSampler::tick(std::int64_t deadline_ns) {
  Output out;
  ++stats_.ticks;
  const std::uint32_t counter = counter_++;
  for (Device& d : devices_)
    if (d.stale) try_reprobe(d);
  if (baro_ && baro_->stale) try_reprobe(*baro_);

  Device& gyro = devices_[static_cast<std::size_t>(gyro_device_)];
  Device& accel = devices_[static_cast<std::size_t>(accel_device_)];
  const bool shared = gyro_device_ == accel_device_;
  bool imu_ok = !gyro.stale && !accel.stale;

  if (imu_ok) {
    // Poll data-ready: ten polls per period is fine-grained enough to stamp within 10% of it.
    const std::int64_t poll_ns = std::max<std::int64_t>(50'000, static_cast<std::int64_t>(1e8 / timing_.rate_hz));
    for (;;) {
      if (!gyro.ready_latched) {
        const I2cError e = with_retry([&] { return gyro.chip->data_ready(*bus_, gyro.ready_latched); });
        note_result(gyro, e);
        if (e != I2cError::kOk) { imu_ok = false; break; }
      }
      if (!shared && !accel.ready_latched) {
        const I2cError e = with_retry([&] { return accel.chip->data_ready(*bus_, accel.ready_latched); });
        note_result(accel, e);
        if (e != I2cError::kOk) { imu_ok = false; break; }
      }
      if (gyro.ready_latched && (shared || accel.ready_latched)) break;
      if (monotonic_now_ns() + poll_ns > deadline_ns) {
        ++stats_.not_ready;
        imu_ok = false;
        break;
      }
      sleep_for_ns(poll_ns);
    }
  }

  if (imu_ok) {
    const std::int64_t t_ns = monotonic_now_ns();
    ChipReading g{}, a{};
    I2cError e = with_retry([&] { return gyro.chip->read(*bus_, g); });
    note_result(gyro, e);
    if (e == I2cError::kOk && !shared) {
      e = with_retry([&] { return accel.chip->read(*bus_, a); });
      note_result(accel, e);
    } else {
      a = g;
    }
    gyro.ready_latched = accel.ready_latched = false;
    if (e == I2cError::kOk) {
      out.has_imu = true;
      out.imu.t_ns = t_ns;
      out.imu.counter = counter;
      out.imu.gyro_rad_s = gyro.spec.axes.apply(g.gyro_rad_s);
      out.imu.accel_m_s2 = accel.spec.axes.apply(a.accel_m_s2);
      out.imu.flags = kImuGyroValid | kImuAccelValid;
      if (g.gyro_saturated) out.imu.flags |= kImuGyroSaturated;
      if (a.accel_saturated) out.imu.flags |= kImuAccelSaturated;
      if (g.gyro_saturated || a.accel_saturated) ++stats_.saturated;
      ++stats_.imu_samples;
      if (last_sample_t_ns_ != 0 && counter != last_sample_counter_) {
        const double per_step = static_cast<double>(t_ns - last_sample_t_ns_) / (counter - last_sample_counter_);
        stats_.mean_interval_ns = stats_.mean_interval_ns == 0.0 ? per_step : 0.99 * stats_.mean_interval_ns + 0.01 * per_step;
        stats_.drift_ppm = (stats_.mean_interval_ns * timing_.rate_hz / 1e9 - 1.0) * 1e6;
      }
      last_sample_t_ns_ = t_ns;
      last_sample_counter_ = counter;
    }
  }
  if (!out.has_imu) ++stats_.missed;

  if (mag_device_ >= 0) {
    Device& mag = devices_[static_cast<std::size_t>(mag_device_)];
    bool ready = false;
    if (!mag.stale) {
      I2cError e = with_retry([&] { return mag.chip->data_ready(*bus_, ready); });
      note_result(mag, e);
      if (e == I2cError::kOk && ready) {
        const std::int64_t t_ns = monotonic_now_ns();
        ChipReading m{};
        e = with_retry([&] { return mag.chip->read(*bus_, m); });
        note_result(mag, e);
        if (e == I2cError::kOk) {
          out.has_mag = true;
          out.mag.t_ns = t_ns;
          out.mag.counter = mag_counter_++;
          out.mag.mag_uT = mag.spec.axes.apply(m.mag_uT);
          out.mag.flags = kMagValid | (m.mag_saturated ? kMagSaturated : 0);
          ++stats_.mag_samples;
        }
      }
    }
  }
  if (baro_ && !baro_->stale) poll_baro(out);
  return out;
}

void I2cImuSampler::poll_baro(Output& out) {
  BaroDevice& b = *baro_;
  const std::int64_t t_ns = monotonic_now_ns();
  BaroReading reading{};
  bool fresh = false;
  const I2cError e = with_retry([&] { return b.chip->poll(*bus_, t_ns, reading, fresh); });
  note_result(b, e);
  if (e != I2cError::kOk || !fresh) return;
  out.has_baro = true;
  out.baro.t_ns = t_ns;
  out.baro.pressure_pa = reading.pressure_pa;
  out.baro.temperature_degc = reading.temperature_degc;
  out.baro.counter = baro_counter_++;
  out.baro.flags = kBaroValid;
  ++stats_.baro_samples;
}

}  // namespace insd::imu_io
