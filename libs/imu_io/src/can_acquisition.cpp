#include "insd/imu_io/can_acquisition.hpp"

#include <spdlog/spdlog.h>

namespace insd::imu_io {
namespace {

const char* to_string(CanBusState s) {
  switch (s) {
    case CanBusState::kActive: return "error-active";
    case CanBusState::kWarning: return "error-warning";
    case CanBusState::kPassive: return "error-passive";
    case CanBusState::kBusOff: return "bus-off";
  }
  return "?";
}

void log_stats(const MbedFrameAssembler& a, const CanSourceConfig& c) {
  const MbedStreamStats& s = a.stream();
  const CanBusStats& b = a.bus();
  spdlog::info("imu_can {}: {} frames, {} samples ({} mag, {} baro), {} lost ({} incomplete), {} out of order, {} duplicates, "
               "{} malformed; bus {} ({} error frames, {} bus-off, {} passive, {} overflow); mbed clock drift {:.1f} ppm, "
               "{} clock restart(s)",
               c.replay ? c.log_file : c.interface, s.frames, s.imu_samples, s.mag_samples, s.baro_samples, s.lost_samples,
               s.incomplete, s.out_of_order, s.duplicates, s.malformed, to_string(b.state), b.error_frames,
               b.bus_off, b.error_passive, b.controller_overflow, a.clock().drift_ppm(), a.clock().resets());
}

}  // namespace

Status run_can_acquisition(SourceContext& ctx, CanFrameSource& source, MbedFrameAssembler& assembler,
                           const CanSourceConfig& config) {
  assembler.set_source_id(ctx.source_id());
  const auto stats_every_ns = static_cast<std::int64_t>(config.stats_interval_s * 1e9);
  std::int64_t next_stats_ns = ctx.now_ns() + stats_every_ns;
  // On the log's clock (full-speed replay) the first frame starts the heartbeat watch; live, the
  // start does, so an mbed silent from the beginning is reported too.
  const bool log_clock = config.replay && source.as_fast_as_possible();
  std::int64_t last_frame_ns = log_clock ? -1 : ctx.now_ns();
  bool down = false, silent = false;
  std::uint64_t malformed_reported = 0, bad_lines = 0;
  CanBusState state = CanBusState::kActive;
  MbedFrameAssembler::Output out;
  CanRx rx;
  Status result = Status::ok();
  while (!ctx.stop_requested()) {
    const CanReadStatus st = source.next(rx, 100);
    if (st == CanReadStatus::kEnd) break;
    if (st == CanReadStatus::kError) {
      if (config.replay) { result = Status::error("imu_can: " + source.error()); break; }
      spdlog::warn("imu_can {}: {} (re-opening)", config.interface, source.error());
      continue;
    }
    if (st == CanReadStatus::kDown) {
      if (!down) spdlog::warn("imu_can {}: interface down ({}); re-opening every {} ms", config.interface, source.error(), config.reopen_interval_ms);
      down = true;
      continue;
    }
    if (st == CanReadStatus::kMalformed) {
      ctx.count_malformed(1);
      if (++bad_lines <= 5 || bad_lines % 1000 == 0) spdlog::warn("imu_can: dropped malformed input ({} so far): {}", bad_lines, source.error());
      continue;
    }
    const std::int64_t now_ns = log_clock ? rx.t_ns : ctx.now_ns();
    if (st == CanReadStatus::kFrame) {
      if (down) spdlog::info("imu_can {}: interface back up", config.interface);
      down = false;
      last_frame_ns = now_ns;
      assembler.on_frame(rx.frame, rx.t_ns, out);
      for (int i = 0; i < out.n; ++i) ctx.push(out.records[i]);
      const std::uint64_t malformed = assembler.stream().malformed;
      if (malformed > malformed_reported) {
        ctx.count_malformed(malformed - malformed_reported);
        malformed_reported = malformed;
      }
      if (assembler.bus().state != state) {
        state = assembler.bus().state;
        if (state == CanBusState::kActive) spdlog::info("imu_can {}: bus {}", config.interface, to_string(state));
        else spdlog::warn("imu_can {}: bus {}", config.interface, to_string(state));
      }
    }
    // A silent mbed: no status frame (or nothing at all) within the heartbeat timeout.
    const std::int64_t last_status = assembler.stream().last_status_t_ns;
    const std::int64_t heard_ns = last_status != 0 ? last_status : last_frame_ns;
    const bool now_silent = heard_ns >= 0 && now_ns - heard_ns > config.heartbeat_timeout_ns;
    if (now_silent && !silent) spdlog::warn("imu_can {}: no MBED_STATUS heartbeat for {:.1f} s", config.interface, static_cast<double>(now_ns - heard_ns) * 1e-9);
    if (!now_silent && silent) spdlog::info("imu_can {}: mbed heartbeat back", config.interface);
    silent = now_silent;
    if (stats_every_ns > 0 && now_ns >= next_stats_ns) {
      log_stats(assembler, config);
      next_stats_ns = now_ns + stats_every_ns;
    }
  }
  log_stats(assembler, config);
  return result;
}

}  // namespace insd::imu_io
