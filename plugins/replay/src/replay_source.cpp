#include "insd/replay/replay_source.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <new>

#include <spdlog/spdlog.h>

#include "insd/asl/data_error.hpp"
#include "insd/replay/replay_data.hpp"
#include "insd/time.hpp"

namespace insd::replay {

namespace {

// Longest single sleep, so a stop request is seen promptly even across a long data gap.
constexpr std::int64_t kMaxSleep_ns = 100'000'000;

// Sleeps until CLOCK_MONOTONIC reaches deadline_ns or a stop is requested; false when stopped.
bool sleep_until(std::int64_t deadline_ns, const SourceContext& ctx) {
  while (!ctx.stop_requested()) {
    const std::int64_t now = monotonic_ns();
    if (now >= deadline_ns) return true;
    sleep_until_monotonic_ns(std::min(deadline_ns, now + kMaxSleep_ns));
  }
  return false;
}

void shift_time(SensorRecord& r, std::int64_t offset_ns) {
  switch (r.kind) {
    case RecordKind::kImu: r.imu.t_ns += offset_ns; break;
    case RecordKind::kMag: r.mag.t_ns += offset_ns; break;
    case RecordKind::kGnss: r.gnss.t_ns += offset_ns; break;
    case RecordKind::kBaro: r.baro.t_ns += offset_ns; break;
    default: r.truth.t_ns += offset_ns; break;
  }
}

}  // namespace

Status ReplaySource::configure(const PluginConfig& config) {
  instance_ = std::string(config.instance_name);
  try {
    if (Status st = parse_replay_options(config.options, options_); !st) return st;
    // A relative path is relative to the config file, so a config and its data travel together.
    if (options_.path.is_relative() && !config.config_path.empty()) {
      const std::filesystem::path base = std::filesystem::path(config.config_path).parent_path();
      if (!std::filesystem::exists(options_.path) && std::filesystem::exists(base / options_.path)) {
        options_.path = base / options_.path;
      }
    }
    if (!std::filesystem::is_directory(options_.path)) {
      return Status::error("data-set folder '" + options_.path.string() + "' does not exist");
    }
    if (!std::filesystem::exists(options_.path / "imu0" / "data.csv")) {
      return Status::error("data set '" + options_.path.string() + "' has no imu0/data.csv");
    }
    info_ = asl::read_dataset_info(options_.path);
    site_ = asl::site_info_of(info_);
    if (options_.body_frame) site_.body_frame = *options_.body_frame;
    return Status::ok();
  } catch (const std::exception& e) {
    return Status::error(e.what());
  }
}

Status ReplaySource::run(SourceContext& ctx) {
  // Nothing may escape into the runtime's thread.
  try {
    return run_checked(ctx);
  } catch (const std::bad_alloc&) {
    return Status::error("out of memory loading '" + options_.path.string() + "'");
  } catch (const std::exception& e) {
    return Status::error(e.what());
  }
}

Status ReplaySource::run_checked(SourceContext& ctx) {
  ReplayData data = ReplayData::load(options_, info_, ctx.source_id());
  if (data.malformed() > 0) ctx.count_malformed(data.malformed());
  // The statistics a serial receiver's source logs, for the replayed receiver.
  const nmea::FramerCounters& framing = data.nmea_framing();
  if (framing.lines > 0 || framing.garbage_bytes > 0) {
    spdlog::info("{}: gnss0/nmea.log: {}", instance_, nmea::describe(framing));
  }
  const bool real_time = !options_.max_speed();
  const std::int64_t start_mono = monotonic_ns();
  const std::int64_t offset_ns = real_time ? start_mono - data.first_t_ns() : 0;
  std::int64_t last_t = std::numeric_limits<std::int64_t>::min();
  while (std::optional<SensorRecord> r = data.next()) {
    if (ctx.stop_requested()) return Status::ok();
    const std::int64_t t_data = r->t_ns();
    if (real_time) {
      const double since_first_ns = static_cast<double>(t_data - data.first_t_ns()) / options_.speed;
      if (!sleep_until(start_mono + static_cast<std::int64_t>(since_first_ns), ctx)) return Status::ok();
      shift_time(*r, offset_ns);
    }
    // Lockstep: push() waits for space and is false only when the service stops. Real time: false
    // means the ring was full; the runtime has counted the drop, and the replay goes on.
    if (!ctx.push(*r) && (ctx.lockstep() || ctx.stop_requested())) return Status::ok();
    last_t = r->t_ns();
  }
  // No record older than the last one is to come: lets lockstep run the final cycles.
  if (last_t != std::numeric_limits<std::int64_t>::min()) ctx.advance_watermark(last_t);
  return Status::ok();
}

}  // namespace insd::replay
