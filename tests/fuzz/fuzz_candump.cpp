// libFuzzer entry for a candump log replayed by the imu_can source, end to end: the bytes are the
// log file (in memory, through /proc/self/fd of a memfd, so the real CandumpSource opens and reads
// it), and run_can_acquisition drives it through the mbed frame assembler into a recording
// SourceContext, exactly as the plugin does at replay_speed = "max". Bad lines must be counted
// and dropped; records must come out in time order; nothing may crash or trip a sanitizer.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <spdlog/spdlog.h>

#include "can_checks.hpp"
#include "insd/imu_io/can_acquisition.hpp"
#include "insd/imu_io/can_config.hpp"
#include "insd/imu_io/candump.hpp"
#include "insd/imu_io/mbed_assembler.hpp"

namespace {

class RecordingContext final : public insd::SourceContext {
 public:
  bool push(const insd::SensorRecord& record) override {
    order_(record);
    return true;
  }
  void count_malformed(std::uint64_t n) override { malformed_ += n; }
  void advance_watermark(std::int64_t) override {}
  bool stop_requested() const override { return false; }
  bool lockstep() const override { return true; }
  std::uint16_t source_id() const override { return 3; }
  std::int64_t now_ns() const override { return 0; }

 private:
  insd::fuzz::RecordOrderCheck order_;
  std::uint64_t malformed_ = 0;
};

int g_fd = -1;
std::string g_path;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);  // the per-run statistics line would drown the output
  g_fd = memfd_create("fuzz_candump", 0);
  if (g_fd < 0) std::abort();
  g_path = "/proc/self/fd/" + std::to_string(g_fd);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (g_fd < 0) LLVMFuzzerInitialize(nullptr, nullptr);
  if (ftruncate(g_fd, 0) != 0) std::abort();
  if (size > 0 && pwrite(g_fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();

  insd::imu_io::CanSourceConfig config;
  config.replay = true;
  config.log_file = g_path;
  config.replay_speed = 0.0;  // as fast as possible, on the log's own clock
  insd::imu_io::CandumpSource source(g_path, config.replay_speed);
  if (!source.open()) std::abort();
  insd::imu_io::MbedFrameAssembler assembler;
  RecordingContext ctx;
  const insd::Status st = insd::imu_io::run_can_acquisition(ctx, source, assembler, config);
  if (!st) std::abort();  // a log that reads to its end is not an error, whatever is in it
  return 0;
}
