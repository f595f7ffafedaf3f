// Runs the service in-process with the reliability plugins and a capturing sink, and checks
// the rings' accounting on every run.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "insd/config/service_config.hpp"
#include "insd/core/accounting.hpp"
#include "insd/core/service.hpp"
#include "fault_config.hpp"

namespace insd::test {

// What the runtime forwards (written on the sink thread, read after the service stopped).
class CaptureSink final : public Sink {
 public:
  Status configure(const PluginConfig&) override { return Status::ok(); }
  std::uint32_t wanted_kinds() const override { return kAllKinds; }
  Status start() override { return Status::ok(); }
  void consume(const OutputRecord& r) override {
    if (r.kind == RecordKind::kNav) nav.push_back(r.nav);
    else if (r.kind == RecordKind::kDiagnostics) diag.push_back(r.diag);
    else if (r.kind == RecordKind::kImu) imu.push_back(r.imu);
    else if (r.kind == RecordKind::kGnss) gnss.push_back(r.gnss);
  }
  std::vector<NavState> nav;
  std::vector<Diagnostics> diag;
  std::vector<ImuSample> imu;
  std::vector<GnssFix> gnss;
};

struct RunResult {
  int exit_code = -1;
  bool built = false;
  std::vector<NavState> nav;
  std::vector<Diagnostics> diag;
  std::vector<ImuSample> imu;
  std::vector<GnssFix> gnss;
  Diagnostics accounting{};  // Service::final_accounting()
  const StreamStats& source(int i) const { return diag.back().sources[i]; }
};

inline std::string with_plugins(const std::string& body) {
  return "[runtime]\nplugin_path = [\"" RELIABILITY_PLUGIN_DIR "\"]\nlock_memory = false\n" + body;
}

// Every ring of the run adds up: in the final counts, and in the last Diagnostics the sinks saw.
inline void expect_balanced_books(const RunResult& r) {
  for (int i = 0; i < r.accounting.n_sources; ++i)
    EXPECT_EQ(core::accounting_error("source", r.accounting.sources[i]), "");
  for (int i = 0; i < r.accounting.n_sinks; ++i)
    EXPECT_EQ(core::accounting_error("sink", r.accounting.sinks[i]), "");
  if (r.diag.empty()) return;
  const Diagnostics& last = r.diag.back();
  for (int i = 0; i < last.n_sources; ++i) {
    EXPECT_EQ(core::accounting_error("source", last.sources[i]), "");
    EXPECT_FALSE(last.sources[i].flags & kStreamUnbalanced);
  }
}

// Extra sinks (built in code) go in before the capture sink.
inline RunResult run_service(const std::string& toml, double duration_s = 0.0,
                       std::vector<std::unique_ptr<Sink>> extra_sinks = {}, double sink_stop_timeout_s = 5.0) {
  RunResult out;
  loader::PluginLoader loader;
  config::LoadResult cfg = config::parse_service_config(toml, "reliability.toml", loader);
  EXPECT_TRUE(cfg.config.has_value()) << config::format_issues(cfg.issues);
  if (!cfg.config) return out;
  core::Service service(std::move(*cfg.config), loader);
  for (std::size_t i = 0; i < extra_sinks.size(); ++i)
    service.add_sink("extra" + std::to_string(i), std::move(extra_sinks[i]), 256);
  auto sink = std::make_unique<CaptureSink>();
  CaptureSink* capture = sink.get();
  service.add_sink("capture", std::move(sink), 1 << 15);
  service.set_sink_stop_timeout(sink_stop_timeout_s);
  const Status st = service.build();
  EXPECT_TRUE(st.is_ok()) << st.message();
  if (!st) return out;
  out.built = true;
  EXPECT_TRUE(service.start().is_ok());
  out.exit_code = service.run_until_stopped(duration_s);
  out.nav = capture->nav;
  out.diag = capture->diag;
  out.imu = capture->imu;
  out.gnss = capture->gnss;
  out.accounting = service.final_accounting();
  return out;
}

inline bool finite_attitude(const NavState& s) {
  for (double v : s.q_nb)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace insd::test
