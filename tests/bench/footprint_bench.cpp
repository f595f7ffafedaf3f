// insd's footprint on a Pi-class board (issue 16): starts the real insd on the default run
// (`make run`: config/default.toml) and on the 1 kHz load pipeline (tests/soak/load_bench.py's
// config, without stress-ng or cyclictest), samples /proc/PID/status while it runs, and prints
// VmRSS, VmHWM and VmLck (the largest seen), with the bytes the estimator copies into rings per
// cycle, computed from the record sizes and the rates of each record kind in the config, and
// the memory the sink rings take: as each sink slot was (a whole OutputRecord) and as it is now
// (sink_slot.hpp).
//   build/release/bin/bench_footprint [--duration S] [--insd PATH]
// --insd measures another build's insd (e.g. main's) on the same configs; the traffic columns
// are this build's record sizes either way.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "insd/config/service_config.hpp"
#include "insd/core/channels.hpp"
#include "insd/core/sink_slot.hpp"
#include "insd/loader/plugin_loader.hpp"

namespace fs = std::filesystem;
using namespace insd;

namespace {

struct Memory {
  long rss_kb = 0, hwm_kb = 0, lck_kb = 0, threads = 0;
};

long status_field(const std::string& status, const char* key) {
  const std::size_t at = status.find(std::string("\n") + key + ":");
  return at == std::string::npos ? -1 : std::atol(status.c_str() + at + std::strlen(key) + 2);
}

bool read_status(pid_t pid, Memory& m) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = "\n" + ss.str();
  const long rss = status_field(s, "VmRSS");
  if (rss < 0) return false;  // exiting: the figures are gone
  m.rss_kb = std::max(m.rss_kb, rss);
  m.hwm_kb = std::max(m.hwm_kb, status_field(s, "VmHWM"));
  m.lck_kb = std::max(m.lck_kb, status_field(s, "VmLck"));
  m.threads = std::max(m.threads, status_field(s, "Threads"));
  return true;
}

// Runs insd on `config` for `duration_s` of wall time, its output into `log`; the largest
// figures seen while it ran.
Memory measure(const std::string& insd, const fs::path& config, double duration_s, const fs::path& log, int& exit_code) {
  const std::string dur = std::to_string(duration_s);
  std::fflush(nullptr);  // or the child would write out what this process has buffered
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    dup2(fileno(stdout), 2);
    execl(insd.c_str(), insd.c_str(), "--config", config.c_str(), "--duration", dur.c_str(), nullptr);
    _exit(127);
  }
  Memory m;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    read_status(pid, m);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return m;
}

// Records of each kind per second the pipeline carries (the simulator's rates; truth comes
// with every IMU sample, one NavState a cycle, one Diagnostics a period).
struct KindRates {
  double hz[static_cast<int>(RecordKind::kCount)] = {};
};

KindRates kind_rates(const config::ServiceConfig& c) {
  KindRates r;
  auto set = [&r](RecordKind k, double hz) { r.hz[static_cast<int>(k)] += hz; };
  for (const auto& s : c.sources) {
    if (s.plugin != "sim") continue;  // only the simulator's rates are known from its options
    const double imu = s.options["imu_rate_hz"].value_or(0.0);
    set(RecordKind::kImu, imu);
    set(RecordKind::kTruth, imu);
    if (s.options["mag_enabled"].value_or(true)) set(RecordKind::kMag, s.options["mag_rate_hz"].value_or(0.0));
    if (s.options["gps_enabled"].value_or(true)) set(RecordKind::kGnss, s.options["gps_rate_hz"].value_or(0.0));
  }
  set(RecordKind::kNav, c.runtime.rate_hz);
  set(RecordKind::kDiagnostics, 1.0 / c.runtime.diagnostics_period_s);
  return r;
}

struct Traffic {
  double source_bytes = 0;               // into the source rings, per cycle
  double sink_before = 0, sink_now = 0;  // into the sink rings, per cycle
  double ring_kb_before = 0, ring_kb_now = 0;
  std::string note;
};

// What the sinks of the config ask for comes from the sink plugins themselves (configured, not
// started); the sizes from the records and the slot.
Traffic traffic(const fs::path& config_path) {
  Traffic t;
  loader::PluginLoader loader;
  config::LoadResult loaded = config::load_service_config(config_path.string(), loader);
  if (!loaded.config) {
    t.note = "config not valid:\n" + config::format_issues(loaded.issues);
    return t;
  }
  const config::ServiceConfig& c = *loaded.config;
  const KindRates rates = kind_rates(c);
  const double per_cycle = 1.0 / c.runtime.rate_hz;
  for (int k = 0; k < static_cast<int>(RecordKind::kCount); ++k)
    if (static_cast<RecordKind>(k) != RecordKind::kNav && static_cast<RecordKind>(k) != RecordKind::kDiagnostics)
      t.source_bytes += rates.hz[k] * per_cycle * static_cast<double>(sizeof(SensorRecord));
  for (const auto& kc : c.sinks) {
    std::string err;
    const PluginDescriptor* d = loader.load(kc.plugin, PluginKind::kSink, err);
    auto sink = d ? loader::PluginLoader::instantiate<Sink>(*d) : nullptr;
    if (!sink || !sink->configure(PluginConfig{kc.options, kc.plugin, config_path.string(), {}})) {
      t.note += "sink " + kc.plugin + " could not be configured " + err + "; ";
      continue;
    }
    const std::uint32_t wanted = sink->wanted_kinds();
    for (int k = 0; k < static_cast<int>(RecordKind::kCount); ++k) {
      if ((wanted & kind_bit(static_cast<RecordKind>(k))) == 0) continue;
      const double n = rates.hz[k] * per_cycle;
      t.sink_before += n * static_cast<double>(sizeof(OutputRecord));
      t.sink_now += n * static_cast<double>(core::payload_bytes(static_cast<RecordKind>(k)));
    }
    const auto cap = static_cast<double>(kc.ring_capacity);
    t.ring_kb_before += cap * static_cast<double>(sizeof(OutputRecord)) / 1024.0;
    t.ring_kb_now += (cap * static_cast<double>(sizeof(core::SinkSlot)) +
                      static_cast<double>(core::SinkChannel::kDiagCapacity * sizeof(Diagnostics))) / 1024.0;
  }
  return t;
}

fs::path this_bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 20.0;
  std::string insd = (this_bin_dir() / "insd").string();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--duration") duration_s = std::atof(argv[i + 1]);
    else if (a == "--insd") insd = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: %s [--duration S] [--insd PATH]\n", argv[0]);
      return 2;
    }
  }
  const fs::path src = INSD_SOURCE_DIR;
  char tmpl[] = "/tmp/insd-footprint-XXXXXX";
  const fs::path tmp = mkdtemp(tmpl);
  const fs::path load_config = tmp / "load.toml";
  const std::string write = "python3 '" + (src / "tests/soak/load_bench.py").string() + "' --write-config '" +
                            load_config.string() + "'";
  if (std::system(write.c_str()) != 0) {
    std::fprintf(stderr, "could not write the load config: %s\n", write.c_str());
    return 1;
  }
  struct Run {
    const char* name;
    fs::path config;
  } runs[] = {{"make run (default.toml)", src / "config/default.toml"}, {"load 1 kHz (load_bench.py)", load_config}};

  std::printf("== bench_footprint: %s, %.0f s per run; memory = the largest of /proc/PID/status while it ran\n",
              insd.c_str(), duration_s);
  std::printf("   ring bytes/cycle: what the estimator copies into the rings per cycle, sink slots as they were\n"
              "   (a %zu-byte OutputRecord each) -> as they are (the kind's own bytes; slot %zu B, Diagnostics beside)\n",
              sizeof(OutputRecord), sizeof(core::SinkSlot));
  std::printf("%-28s %9s %9s %9s %7s %12s %22s %22s\n", "run", "VmRSS kB", "VmHWM kB", "VmLck kB", "threads",
              "source B/cyc", "sink B/cycle was->now", "sink rings kB was->now");
  int worst = 0;
  for (const Run& r : runs) {
    int code = 0;
    const Memory m = measure(insd, r.config, duration_s, tmp / (std::string(r.name).substr(0, 4) + ".log"), code);
    const Traffic t = traffic(r.config);
    char sink_b[64], ring_kb[64];
    std::snprintf(sink_b, sizeof sink_b, "%.0f -> %.0f", t.sink_before, t.sink_now);
    std::snprintf(ring_kb, sizeof ring_kb, "%.0f -> %.0f", t.ring_kb_before, t.ring_kb_now);
    std::printf("%-28s %9ld %9ld %9ld %7ld %12.0f %22s %22s\n", r.name, m.rss_kb, m.hwm_kb, m.lck_kb, m.threads,
                t.source_bytes, sink_b, ring_kb);
    if (!t.note.empty()) std::printf("   %s\n", t.note.c_str());
    if (code != 0) {
      std::printf("   insd exited with %d (log kept in %s)\n", code, tmp.c_str());
      worst = 1;
    }
  }
  if (worst == 0) fs::remove_all(tmp);
  return worst;
}
