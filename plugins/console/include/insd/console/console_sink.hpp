// The "console" sink: one human-readable status line per Diagnostics record (the runtime sends
// one a second) and, at stop(), a machine-readable score against the truth:
//
//   summary: attitude_rms_deg=<x> heading_rms_deg=<y> samples=<n> after_s=<skip>
//
// Scoring: each NavState is paired with the Truth of the same timestamp (NavState.t_ns is its
// newest IMU sample, and a source emits that sample's Truth before it, so the truth is already
// here when the estimate arrives). The total attitude error is the angle of q_truth^-1 q_nav;
// the heading error is the wrapped difference of the ZYX yaws. The RMS covers every paired Nav
// more than `skip_s` after the first Nav (alignment is not scored).
//
// Runs on the sink thread; stdout may block, which never stalls the estimator. No allocation
// per record: truths wait in a fixed ring.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <iterator>

#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::console {

inline constexpr OptionSpec kConsoleOptions[] = {
    {.key = "skip_s", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "seconds after the first estimate that the summary's RMS leaves out (alignment)",
     .min = 0.0, .max = 1e6},
    {.key = "every_n", .type = OptionType::kInteger, .default_toml = "1",
     .meaning = "print a status line for every n-th Diagnostics record (1 = every one, ~1/s)",
     .min = 1.0, .max = 1e6},
    {.key = "quiet", .type = OptionType::kBool, .default_toml = "false",
     .meaning = "no status lines, only the summary at the end"},
    {.key = "truth_max_age_ms", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "pair an estimate with the newest truth at most this much older when none has "
                "its exact timestamp (0 = exact match only)",
     .min = 0.0, .max = 1000.0},
};

// Running RMS of the attitude and heading errors.
struct ErrorScore {
  double sum_att_sq_rad2 = 0.0;
  double sum_heading_sq_rad2 = 0.0;
  std::uint64_t samples = 0;
  double attitude_rms_deg() const;
  double heading_rms_deg() const;
};

class ConsoleSink final : public Sink {
 public:
  explicit ConsoleSink(std::FILE* out = stdout) : out_(out) {}

  Status configure(const PluginConfig& config) override;
  std::uint32_t wanted_kinds() const override;
  Status start() override { return Status::ok(); }
  void consume(const OutputRecord& record) override;
  void flush() override;
  void stop() override;

  const ErrorScore& score() const { return score_; }

 private:
  struct TruthAttitude {
    std::int64_t t_ns = 0;
    Quat q_nb{1.0, 0.0, 0.0, 0.0};
  };
  static constexpr std::size_t kTruthRing = 1024;  // > 10 s of 100 Hz truth: ample for any lag

  void on_truth(const Truth& t);
  void on_nav(const NavState& nav);
  void on_diagnostics(const Diagnostics& d);
  const TruthAttitude* find_truth(std::int64_t t_ns) const;

  std::FILE* out_;
  double skip_s_ = 5.0;
  std::int64_t every_n_ = 1;
  bool quiet_ = false;
  std::int64_t truth_max_age_ns_ = 0;

  std::array<TruthAttitude, kTruthRing> truths_{};
  std::size_t truth_count_ = 0;  // total received; newest at (truth_count_ - 1) % kTruthRing

  NavState last_nav_{};
  bool have_nav_ = false;
  std::int64_t first_nav_ns_ = 0;
  bool have_error_ = false;
  double last_att_err_rad_ = 0.0, last_heading_err_rad_ = 0.0;
  ErrorScore score_{};
  std::uint64_t diagnostics_seen_ = 0;
  bool stopped_ = false;
};

}  // namespace insd::console
