// Shared by the dds tests: a configured sink on a private domain and namespace, records to feed
// it, and insd-echo run as a separate process (output to a file, so it never blocks on a pipe).
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/dds/dds_sink.hpp"

extern char** environ;

namespace insd::dds::test {

inline std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : fallback;
}

inline std::string loopback_config() {
  return env_or("INSD_SOURCE_DIR", INSD_TEST_SOURCE_DIR) + "/config/cyclonedds-loopback.xml";
}

inline std::string echo_binary() { return env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/insd-echo"; }

// Parallel ctest runs must not see each other: a domain and a namespace of this process's own.
inline int test_domain() { return 10 + static_cast<int>(getpid() % 200); }
inline std::string unique_namespace(const std::string& tag) { return "t" + std::to_string(getpid()) + "_" + tag; }

inline toml::table sink_options(const std::string& ns) {
  toml::table t;
  t.insert("domain", test_domain());
  t.insert("namespace", ns);
  t.insert("cyclone_config", loopback_config());
  return t;
}

// A sink of this plugin family (DdsSink, px4's, ardupilot's) configured with `options` and started.
template <class SinkType = DdsSink>
std::unique_ptr<SinkType> started_sink(const toml::table& options, const char* instance_name = "sink[0] dds") {
  auto sink = std::make_unique<SinkType>();
  const PluginConfig cfg{options, instance_name, "", {}};
  const Status configured = sink->configure(cfg);
  EXPECT_TRUE(configured) << configured.message();
  const Status started = sink->start();
  EXPECT_TRUE(started) << started.message();
  return sink;
}

// Records a level vehicle at rest facing north-east would produce, sample i.
inline OutputRecord imu_record(std::int64_t t_ns, std::uint32_t i) {
  OutputRecord r;
  r.kind = RecordKind::kImu;
  r.imu = ImuSample{};
  r.imu.t_ns = t_ns;
  r.imu.gyro_rad_s = {0.01, -0.02, 0.03};
  r.imu.accel_m_s2 = {0.1, 0.2, -9.81};  // FRD: -g on the down axis at rest
  r.imu.counter = i;
  return r;
}

inline OutputRecord mag_record(std::int64_t t_ns) {
  OutputRecord r;
  r.kind = RecordKind::kMag;
  r.mag = MagSample{};
  r.mag.t_ns = t_ns;
  r.mag.mag_uT = {20.0, 1.0, 45.0};
  return r;
}

inline OutputRecord gnss_record(std::int64_t t_ns) {
  OutputRecord r;
  r.kind = RecordKind::kGnss;
  r.gnss = GnssFix{};
  r.gnss.t_ns = t_ns;
  r.gnss.lat_deg = 48.1;
  r.gnss.lon_deg = 11.5;
  r.gnss.alt_hae_m = 560.0;
  r.gnss.hdop = 1.0f;
  r.gnss.fix_type = FixType::k3D;
  r.gnss.gga_quality = 1;
  r.gnss.satellites = 9;
  return r;
}

inline OutputRecord nav_record(std::int64_t t_ns) {
  OutputRecord r;
  r.kind = RecordKind::kNav;
  r.nav = NavState{};
  r.nav.t_ns = t_ns;
  r.nav.q_nb = {1.0, 0.0, 0.0, 0.0};
  r.nav.p_ned_m = {10.0, 20.0, -3.0};
  r.nav.v_ned_m_s = {1.0, 0.0, 0.0};
  r.nav.att_var_rad2 = {1e-4, 2e-4, 3e-4};
  r.nav.pos_var_m2 = {1.0, 2.0, 3.0};
  r.nav.vel_var_m2_s2 = {0.1, 0.1, 0.1};
  r.nav.validity = kNavAttitudeValid | kNavHeadingValid | kNavPositionValid | kNavVelocityValid;
  r.nav.health = 0;
  std::snprintf(r.nav.estimator, sizeof r.nav.estimator, "ekf");
  return r;
}

inline OutputRecord diag_record(std::int64_t t_ns) {
  OutputRecord r;
  r.kind = RecordKind::kDiagnostics;
  r.diag = Diagnostics{};
  r.diag.t_ns = t_ns;
  r.diag.n_sources = 1;
  std::snprintf(r.diag.sources[0].name, sizeof r.diag.sources[0].name, "sim");
  r.diag.sources[0].records_in = 100;
  std::snprintf(r.diag.primary, sizeof r.diag.primary, "ekf");
  return r;
}

// A child process writing its stdout (and, when asked, its stderr) to files.
struct Child {
  pid_t pid = -1;
  std::string out_path;
  std::string err_path;  // "" = stderr stays the test's
  int status = -1;
  bool exited = false;

  bool poll() {
    if (exited) return true;
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      status = st;
      exited = true;
    }
    return exited;
  }
  bool wait_for(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!poll() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return exited;
  }
  // SIGINT (insd and insd-echo stop cleanly on it), then wait for the exit.
  void interrupt_and_wait(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    if (!poll()) kill(pid, SIGINT);
    wait_for(timeout);
  }
  bool succeeded() const { return exited && WIFEXITED(status) && WEXITSTATUS(status) == 0; }
  std::vector<std::string> lines() const { return lines_of(out_path); }
  std::vector<std::string> error_lines() const { return lines_of(err_path); }
  static std::vector<std::string> lines_of(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) {
      if (!l.empty()) out.push_back(l);
    }
    return out;
  }
  ~Child() {
    if (pid > 0 && !poll()) {
      kill(pid, SIGCONT);
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
    if (!out_path.empty()) std::remove(out_path.c_str());
    if (!err_path.empty()) std::remove(err_path.c_str());
  }
};

// Cross builds: a program of this build starts behind the emulator ctest names
// (INSD_TEST_EXEC_WRAPPER); a host program (a shell script) with host_program = true starts as is.
inline std::unique_ptr<Child> spawn_process(std::vector<std::string> args, bool capture_stderr = false,
                                            bool host_program = false) {
  std::istringstream wrapper(host_program ? std::string{} : env_or("INSD_TEST_EXEC_WRAPPER", ""));
  std::vector<std::string> words;
  for (std::string w; wrapper >> w;) words.push_back(w);
  args.insert(args.begin(), words.begin(), words.end());
  auto child = std::make_unique<Child>();
  static int n = 0;
  child->out_path = "/tmp/insd_dds_test_" + std::to_string(getpid()) + "_" + std::to_string(n++) + ".out";
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, child->out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (capture_stderr) {
    child->err_path = child->out_path + ".err";
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, child->err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  }
  const int rc = posix_spawn(&child->pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_EQ(rc, 0) << "cannot run " << args[0];
  return child;
}

inline std::unique_ptr<Child> spawn_echo(const std::vector<std::string>& extra, bool capture_stderr = false) {
  std::vector<std::string> args = {echo_binary(), "--domain", std::to_string(test_domain()), "--cyclone-config",
                                   loopback_config()};
  args.insert(args.end(), extra.begin(), extra.end());
  return spawn_process(std::move(args), capture_stderr);
}

inline std::int64_t mono_now_ns() { return monotonic_now_ns(); }

// An insd config: the simulated robot in real time, the complementary filter, and the dds sink on
// this test's domain and namespace over loopback; append more [sink] keys or tables after it.
inline std::string service_config_text(const std::string& ns) {
  std::ostringstream out;
  out << "[runtime]\nrate_hz = 100\npriority = 1\nlock_memory = false\n\n"
      << "[[source]]\nplugin = \"sim\"\nspeed = 1.0\nrandom_seed = 1\n\n"
      << "[estimator]\nprimary = \"complementary\"\n\n"
      << "[[sink]]\nplugin = \"dds\"\ndomain = " << test_domain() << "\nnamespace = \"" << ns << "\"\n"
      << "cyclone_config = \"" << loopback_config() << "\"\n";
  return out.str();
}

// Feeds the sink a 200 Hz IMU, 100 Hz estimate, 10 Hz mag/GNSS/diagnostics stream until `done()`
// or the time runs out. Returns the number of IMU records published.
template <typename Done>
int publish_until(DdsSink& sink, Done done, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  int i = 0;
  while (!done() && std::chrono::steady_clock::now() < end) {
    const std::int64_t t = mono_now_ns();
    sink.consume(imu_record(t, static_cast<std::uint32_t>(i)));
    if (i % 2 == 0) sink.consume(nav_record(t));
    if (i % 20 == 0) {
      sink.consume(mag_record(t));
      sink.consume(gnss_record(t));
      sink.consume(diag_record(t));
    }
    ++i;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return i;
}

// The same until every child has exited.
inline int publish_until_done(DdsSink& sink, std::vector<Child*> children, std::chrono::milliseconds limit) {
  return publish_until(
      sink,
      [&children] {
        for (Child* c : children) {
          if (!c->poll()) return false;
        }
        return true;
      },
      limit);
}

// The number right after the first `key` at or after `from` in a line of insd-echo JSON (or any
// text); NaN when the key is absent. `next` receives where the number starts. (No std::regex:
// GCC 12's <regex> trips -Wmaybe-uninitialized under -O2 with ASan.)
inline double number_after(const std::string& line, const std::string& key, std::size_t from = 0,
                           std::size_t* next = nullptr) {
  const auto at = line.find(key, from);
  if (at == std::string::npos) return std::nan("");
  if (next != nullptr) *next = at + key.size();
  return std::strtod(line.c_str() + at + key.size(), nullptr);
}

// The "topic" of a line of insd-echo --json output ("" when it has none).
inline std::string json_topic(const std::string& line) {
  const std::string key = "{\"topic\":\"";
  if (line.rfind(key, 0) != 0) return "";
  const auto end = line.find('"', key.size());
  return end == std::string::npos ? "" : line.substr(key.size(), end - key.size());
}

}  // namespace insd::dds::test
