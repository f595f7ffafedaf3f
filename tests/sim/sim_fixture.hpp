// Test fixture for the sim source: a SourceContext that collects records, and a helper that
// configures a SimSource from TOML text the way the runtime would.
#pragma once

#include <time.h>

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/plugin.hpp"
#include "insd/sim/sim_source.hpp"
#include "insd/time.hpp"

namespace insd::sim::testing {

class CollectingContext : public SourceContext {
 public:
  explicit CollectingContext(bool lockstep) : lockstep_(lockstep) {}
  bool push(const SensorRecord& r) override {
    records.push_back(r);
    push_times_ns.push_back(monotonic_ns());
    if (stop_after != 0 && records.size() >= stop_after) stop = true;
    return refuse_after == 0 || records.size() < refuse_after;
  }
  void count_malformed(std::uint64_t n) override { malformed += n; }
  void advance_watermark(std::int64_t) override {}
  bool stop_requested() const override { return stop; }
  bool lockstep() const override { return lockstep_; }
  std::uint16_t source_id() const override { return 3; }
  std::int64_t now_ns() const override { return monotonic_ns(); }

  template <RecordKind K>
  std::size_t count() const {
    std::size_t n = 0;
    for (const SensorRecord& r : records) n += r.kind == K ? 1 : 0;
    return n;
  }

  std::vector<SensorRecord> records;
  std::vector<std::int64_t> push_times_ns;
  std::uint64_t malformed = 0;
  std::size_t stop_after = 0;  // request a stop after this many records (0 = never)
  bool stop = false;
  std::size_t refuse_after = 0;  // push() returns false from this record on (0 = never)

 private:
  bool lockstep_;
};

// Parses one `key = value` per line; a later line replaces an earlier one with the same key, so
// tests can start from a preset and override it.
inline toml::table parse_options(const std::string& text) {
  toml::table out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    for (auto&& [key, value] : toml::parse(line)) out.insert_or_assign(key, value);
  }
  return out;
}

// Configures `sim` from an option table as the runtime would.
inline Status configure_table(SimSource& sim, const toml::table& options) {
  const PluginConfig config{options, "source[0] sim", "", SiteInfo{}};
  return sim.configure(config);
}

// Configures `sim` from option lines as the runtime would.
inline Status configure(SimSource& sim, const std::string& toml_text) {
  return configure_table(sim, parse_options(toml_text));
}

// A sim run in lockstep mode (the table says speed = "max") of the given options; all records.
inline std::vector<SensorRecord> run_table(const toml::table& options) {
  SimSource sim;
  const Status st = configure_table(sim, options);
  EXPECT_TRUE(st.is_ok()) << st.message();
  CollectingContext ctx(true);
  const Status r = sim.run(ctx);
  EXPECT_TRUE(r.is_ok()) << r.message();
  return std::move(ctx.records);
}

// A sim run in lockstep ("max") mode with the given extra options; returns all records.
inline std::vector<SensorRecord> run_max(const std::string& extra_toml) {
  return run_table(parse_options("speed = \"max\"\n" + extra_toml));
}

// Options that switch off every random error except the ones a test turns back on.
inline constexpr const char* kNoErrors =
    "gyro_noise_density_deg_s_rthz = 0.0\ngyro_bias_sigma_deg_s = 0.0\n"
    "gyro_bias_rw_deg_s_rts = 0.0\ngyro_scale_sigma = 0.0\ngyro_lsb_deg_s = 0.0\n"
    "accel_noise_density_ug_rthz = 0.0\naccel_bias_sigma_mg = 0.0\naccel_bias_rw_ug_rts = 0.0\n"
    "accel_scale_sigma = 0.0\naccel_lsb_mg = 0.0\nmag_noise_uT = 0.0\nmag_lsb_uT = 0.0\n";

inline constexpr const char* kRestCourse = "course = [{kind = \"stop\", duration_s = 10.0}]\n";

}  // namespace insd::sim::testing
