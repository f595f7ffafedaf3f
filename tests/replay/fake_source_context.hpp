// A SourceContext that keeps everything pushed, for driving a source without the runtime.
#pragma once

#include <vector>

#include "insd/plugin.hpp"
#include "insd/time.hpp"

namespace insd::test {

class FakeSourceContext final : public SourceContext {
 public:
  explicit FakeSourceContext(bool lockstep = true) : lockstep_(lockstep) {}
  bool push(const SensorRecord& r) override {
    records.push_back(r);
    watermark = r.t_ns();
    if (stop_after > 0 && records.size() >= stop_after) stop = true;
    return true;
  }
  void count_malformed(std::uint64_t n) override { malformed += n; }
  void advance_watermark(std::int64_t t_ns) override { watermark = t_ns; }
  bool stop_requested() const override { return stop; }
  bool lockstep() const override { return lockstep_; }
  std::uint16_t source_id() const override { return 3; }
  std::int64_t now_ns() const override { return monotonic_ns(); }

  std::vector<SensorRecord> records;
  std::uint64_t malformed = 0;
  std::int64_t watermark = 0;
  std::size_t stop_after = 0;  // request a stop after this many records (0 = never)
  bool stop = false;  // single-threaded tests only

 private:
  bool lockstep_;
};

}  // namespace insd::test
