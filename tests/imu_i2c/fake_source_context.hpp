// A SourceContext that collects what a source pushes, for tests of imu_i2c and imu_can.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "insd/plugin.hpp"
#include "insd/time.hpp"

namespace insd::test {

class FakeSourceContext final : public SourceContext {
 public:
  // Stop once this many IMU samples have arrived (0 = never on its own).
  explicit FakeSourceContext(std::size_t stop_after_imu = 0, bool lockstep = false)
      : stop_after_imu_(stop_after_imu), lockstep_(lockstep) {}

  bool push(const SensorRecord& r) override {
    records.push_back(r);
    if (r.kind == RecordKind::kImu) imu.push_back(r.imu);
    if (r.kind == RecordKind::kMag) mag.push_back(r.mag);
    if (stop_after_imu_ != 0 && imu.size() >= stop_after_imu_) stop = true;
    return true;
  }
  void count_malformed(std::uint64_t n) override { malformed += n; }
  void advance_watermark(std::int64_t t_ns) override { watermark_ns = t_ns; }
  bool stop_requested() const override { return stop.load(); }
  bool lockstep() const override { return lockstep_; }
  std::uint16_t source_id() const override { return 3; }
  std::int64_t now_ns() const override { return monotonic_ns(); }

  std::vector<SensorRecord> records;
  std::vector<ImuSample> imu;
  std::vector<MagSample> mag;
  std::uint64_t malformed = 0;
  std::int64_t watermark_ns = 0;
  std::atomic<bool> stop{false};

 private:
  std::size_t stop_after_imu_;
  bool lockstep_;
};

}  // namespace insd::test
