// gps_nmea source plugin: an NMEA-0183 receiver on a serial port (the seed's LS20031, any USB or
// UART GNSS receiver).
//
// The thin I/O shell around libs/nmea: open the port (termios raw 8N1), poll() it, cut the bytes
// into sentences (LineFramer, stamped with CLOCK_MONOTONIC when their first byte arrived), assemble
// one GnssFix per receiver epoch (FixAssembler) and push it. A fix is stamped when the first byte
// of its epoch arrived, which is after the epoch it describes: its latency_ns is the `latency_ms`
// option (the receiver's output delay), from which the runtime derives UTC and the INS the age
// of the measurement. A port that disappears (USB receiver
// unplugged, EIO/HUP) is closed and reopened with exponential backoff; that is said once when it
// goes and once when it is back, never per attempt. Optionally sets a MediaTek receiver up (update
// rate, sentence selection, baud) and reports each PMTK001 acknowledgement. All of this runs on
// the source's own thread, so logging here is fine.
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/nmea/line_framer.hpp"
#include "insd/nmea/mtk.hpp"
#include "insd/option_view.hpp"
#include "insd/plugin.hpp"
#include "serial_port.hpp"

namespace insd::gps_nmea {
namespace {

constexpr OptionSpec kOptions[] = {
    {.key = "device", .type = OptionType::kString, .default_toml = "\"/dev/ttyAMA0\"",
     .meaning = "serial device of the receiver (a stable /dev/serial/by-id/ link for USB receivers)"},
    {.key = "baud", .type = OptionType::kInteger, .default_toml = "57600",
     .meaning = "port speed (4800..921600); with mtk_baud, the receiver's rate before the change",
     .min = 4800, .max = 921600},
    {.key = "require_checksum", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "reject sentences without a *hh checksum (a wrong checksum is always rejected)"},
    {.key = "epoch_timeout_ms", .type = OptionType::kFloat, .default_toml = "150.0",
     .meaning = "close a receiver epoch after this much silence (at least two longest sentences at the baud)",
     .min = 10.0,
     .max = 5000.0},
    {.key = "max_sentence_len", .type = OptionType::kInteger, .default_toml = "120",
     .meaning = "longest accepted sentence in characters (longer ones are dropped and counted)", .min = 82,
     .max = 1024},
    {.key = "reopen_min_ms", .type = OptionType::kFloat, .default_toml = "250.0",
     .meaning = "first delay before reopening a vanished port (doubles up to reopen_max_ms)", .min = 10.0,
     .max = 60000.0},
    {.key = "reopen_max_ms", .type = OptionType::kFloat, .default_toml = "5000.0",
     .meaning = "longest delay between attempts to reopen the port", .min = 10.0, .max = 600000.0},
    {.key = "mtk_rate_hz", .type = OptionType::kInteger, .default_toml = "0",
     .meaning = "MediaTek set-up: fix/output rate 1, 5 or 10 Hz (PMTK220); 0 leaves it alone", .min = 0,
     .max = 10},
    {.key = "mtk_sentences", .type = OptionType::kStringArray, .default_toml = "[]",
     .meaning = "MediaTek set-up: sentences to output (GLL RMC VTG GGA GSA GSV, PMTK314); [] leaves it alone"},
    {.key = "mtk_baud", .type = OptionType::kInteger, .default_toml = "0",
     .meaning = "MediaTek set-up: switch the receiver and the port to this baud (PMTK251); 0 keeps baud",
     .min = 0, .max = 115200},
    {.key = "mtk_ack_timeout_ms", .type = OptionType::kFloat, .default_toml = "1000.0",
     .meaning = "how long to wait for each PMTK001 acknowledgement", .min = 10.0, .max = 10000.0},
    // The receiver's wandering position error (SiteInfo): a consumer single-frequency receiver
    // (MTK / LS20031 / u-blox M8 class, no RTK) wanders about 1.5 m over about a minute.
    {.key = "error_tau_s", .type = OptionType::kFloat, .default_toml = "60.0",
     .meaning = "correlation time of the receiver's position error, 0 = white", .min = 0.0, .max = 3600.0},
    {.key = "error_sigma_m", .type = OptionType::kFloat, .default_toml = "1.5",
     .meaning = "1-sigma of the receiver's wandering horizontal position error per axis", .min = 0.0, .max = 100.0},
    // A receiver computes its epoch's solution, then sends it: the first sentence leaves some tens
    // of milliseconds after the epoch (the solution's computation, then the UART). 50 ms is the
    // figure insd's INS has assumed for NMEA receivers (its gnss_latency_s); a PPS line compared
    // with the first byte's stamp measures it for one receiver.
    {.key = "latency_ms", .type = OptionType::kFloat, .default_toml = "50.0",
     .meaning = "the receiver's delay from its fix epoch to the first byte of the epoch's sentences "
                "(GnssFix::latency_ns: UTC and the measurement's age)",
     .min = 0.0, .max = 1000.0},
};

constexpr std::int64_t kNsPerMs = 1'000'000;

std::int64_t ms_to_ns(double ms) { return static_cast<std::int64_t>(ms * 1e6); }

class GpsNmeaSource final : public Source {
 public:
  SiteInfo site_info() const override { return site_; }

  Status configure(const PluginConfig& config) override {
    const Options o(config.options, kOptions);
    name_ = std::string(config.instance_name);
    device_ = o.text("device");
    baud_ = static_cast<int>(o.integer("baud"));
    if (!baud_constant(baud_)) return Status::error(name_ + ": baud " + std::to_string(baud_) + " is not a serial rate");
    options_.require_checksum = o.flag("require_checksum");
    options_.epoch_timeout_ns = ms_to_ns(o.number("epoch_timeout_ms"));
    options_.max_len = static_cast<std::size_t>(o.integer("max_sentence_len"));
    // At low bauds one sentence takes longer than the timeout to arrive (80 characters at 4800
    // baud: 167 ms), which would cut an epoch in two: never wait less than two longest sentences.
    const std::int64_t two_sentences_ns =
        static_cast<std::int64_t>(2.0 * static_cast<double>(options_.max_len) * 10.0 / baud_ * 1e9);
    options_.epoch_timeout_ns = std::max(options_.epoch_timeout_ns, two_sentences_ns);
    reopen_min_ns_ = ms_to_ns(o.number("reopen_min_ms"));
    reopen_max_ns_ = std::max(reopen_min_ns_, ms_to_ns(o.number("reopen_max_ms")));
    ack_timeout_ns_ = ms_to_ns(o.number("mtk_ack_timeout_ms"));
    latency_ns_ = ms_to_ns(o.number("latency_ms"));
    mtk_baud_ = static_cast<int>(o.integer("mtk_baud"));
    if (o.number("error_tau_s") > 0.0 && o.number("error_sigma_m") > 0.0) {
      site_.gnss_error_tau_s = o.number("error_tau_s");
      site_.gnss_error_sigma_m = o.number("error_sigma_m");
    }
    const int rate_hz = static_cast<int>(o.integer("mtk_rate_hz"));
    const std::vector<std::string> sentences = o.texts("mtk_sentences");
    if (mtk_baud_ != 0 && !baud_constant(mtk_baud_)) {
      return Status::error(name_ + ": mtk_baud " + std::to_string(mtk_baud_) + " is not a serial rate");
    }
    std::string error;
    mtk_plan_ = nmea::MtkSetup::plan(rate_hz, mtk_baud_ == baud_ ? 0 : mtk_baud_, sentences, error);
    if (!error.empty()) return Status::error(name_ + ": " + error);
    return Status::ok();
  }

  Status run(SourceContext& ctx) override {
    options_.source_id = ctx.source_id();
    nmea::LineFramer framer(options_.max_len);
    nmea::FixAssembler assembler(options_);
    nmea::MtkSetup setup;
    SerialPort port;
    std::int64_t backoff_ns = reopen_min_ns_;
    std::int64_t next_attempt_ns = 0;
    bool said_absent = false;
    std::uint64_t reported_malformed = 0;
    std::array<char, 1024> buf{};

    auto push = [&](GnssFix f) {
      f.latency_ns = latency_ns_;
      ctx.push(SensorRecord::of(f));
    };
    auto on_line = [&](std::string_view line, std::int64_t t_first_ns) {
      if (line.rfind("$PMTK001,", 0) == 0) on_ack(setup, line);
      if (auto f = assembler.feed(line, t_first_ns)) push(*f);
    };

    while (!ctx.stop_requested()) {
      if (!port.is_open()) {
        const std::int64_t now = ctx.now_ns();
        if (now < next_attempt_ns) {
          std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(next_attempt_ns - now, 50 * kNsPerMs)));
          continue;
        }
        std::string error;
        if (port.open(device_, baud_, error)) {
          if (said_absent) {
            spdlog::info("{}: {} is back", name_, device_);
          } else {
            spdlog::info("{}: reading {} at {} baud", name_, device_, baud_);
          }
          said_absent = false;
          backoff_ns = reopen_min_ns_;
          framer.reset();
          start_setup(port, setup, ctx);
        } else {
          if (!said_absent) {
            spdlog::warn("{}: cannot open {} ({}); retrying every {:.1f} s at most", name_, device_, error,
                         static_cast<double>(reopen_max_ns_) * 1e-9);
          }
          said_absent = true;
          next_attempt_ns = now + backoff_ns;
          backoff_ns = std::min(backoff_ns * 2, reopen_max_ns_);
        }
        continue;
      }

      pollfd p{port.fd(), POLLIN, 0};
      const int r = ::poll(&p, 1, 50);
      const std::int64_t t = ctx.now_ns();  // as close to the bytes' arrival as we can see it
      bool lost = r < 0 && errno != EINTR;
      if (r > 0 && (p.revents & POLLIN)) {
        const ssize_t n = ::read(port.fd(), buf.data(), buf.size());
        if (n > 0) {
          framer.push(std::string_view(buf.data(), static_cast<std::size_t>(n)), t, on_line);
        } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
          lost = true;
        }
      } else if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
        lost = true;
      }
      if (auto f = assembler.poll(t)) push(*f);
      expire_setup(setup, t);

      const std::uint64_t malformed = framer.counters().malformed() + assembler.counters().malformed();
      if (malformed > reported_malformed) ctx.count_malformed(malformed - reported_malformed);
      reported_malformed = malformed;

      if (lost) {
        port.close();
        spdlog::warn("{}: {} disappeared; reopening with backoff", name_, device_);
        said_absent = true;
        next_attempt_ns = t + backoff_ns;
        if (auto f = assembler.poll(t, true)) push(*f);
      }
    }
    if (auto f = assembler.poll(ctx.now_ns(), true)) push(*f);
    spdlog::info("{}: {}: {}; {} accepted, {} malformed, {} unsupported", name_, device_,
                 nmea::describe(framer.counters()), assembler.counters().accepted, assembler.counters().malformed(),
                 assembler.counters()[nmea::Reject::kUnsupported]);
    return Status::ok();
  }

 private:
  SiteInfo site_{};  // the receiver class's error model (options error_tau_s / error_sigma_m)
  void start_setup(SerialPort& port, nmea::MtkSetup& setup, SourceContext& ctx) {
    setup = mtk_plan_;
    for (auto& step : setup.steps()) {
      std::string error;
      if (!port.write_all(step.text, error)) {
        spdlog::warn("{}: cannot send PMTK{}: {}", name_, step.command, error);
        step.state = nmea::MtkSetup::State::kNoReply;
        continue;
      }
      step.sent_ns = ctx.now_ns();
      if (step.command == 251) {
        // The receiver switches as soon as it has read the command; give it a moment.
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (!port.set_baud(mtk_baud_, error)) spdlog::warn("{}: {}", name_, error);
      }
      std::string shown = step.text.substr(0, step.text.size() - 2);
      spdlog::info("{}: sent {}", name_, shown);
    }
  }

  void on_ack(nmea::MtkSetup& setup, std::string_view line) {
    const auto ack = nmea::parse_mtk_ack(line);
    if (!ack) return;
    const auto* step = setup.on_ack(*ack);
    if (step == nullptr) return;
    if (ack->success()) {
      spdlog::info("{}: receiver acknowledged PMTK{}", name_, ack->command);
    } else {
      spdlog::warn("{}: receiver refused PMTK{}: {}", name_, ack->command, nmea::mtk_flag_meaning(ack->flag));
    }
  }

  void expire_setup(nmea::MtkSetup& setup, std::int64_t now_ns) {
    for (const auto* step : setup.expire(now_ns, ack_timeout_ns_)) {
      if (step->command == 251) {
        spdlog::info("{}: no acknowledgement of PMTK251 (usual: it is sent at the new rate)", name_);
      } else {
        spdlog::warn("{}: no acknowledgement of PMTK{} within {:.0f} ms: is the receiver a MediaTek?", name_,
                     step->command, static_cast<double>(ack_timeout_ns_) * 1e-6);
      }
    }
  }

  std::string name_ = "gps_nmea";
  std::string device_;
  int baud_ = 57600;
  int mtk_baud_ = 0;
  nmea::FixAssembler::Options options_{};
  std::int64_t reopen_min_ns_ = 250 * kNsPerMs;
  std::int64_t reopen_max_ns_ = 5000 * kNsPerMs;
  std::int64_t ack_timeout_ns_ = 1000 * kNsPerMs;
  std::int64_t latency_ns_ = 50 * kNsPerMs;
  nmea::MtkSetup mtk_plan_;
};

}  // namespace
}  // namespace insd::gps_nmea

INSD_REGISTER_PLUGIN(kSource, insd::gps_nmea::GpsNmeaSource, "gps_nmea", "1.0",
                     "NMEA-0183 GNSS receiver on a serial port (GGA/RMC/VTG/GSA/GLL/ZDA/GNS), MediaTek set-up",
                     insd::gps_nmea::kOptions)
