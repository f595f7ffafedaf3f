// The gps_nmea plugin for real: loaded from its .so, reading a pseudo-terminal (openpty) that this
// test feeds with a capture at its real rate, with a fake SourceContext collecting the fixes.
#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/nmea/mtk.hpp"
#include "insd/plugin.hpp"
#include "insd/time.hpp"
#include "test_data.hpp"

namespace insd::nmea {
namespace {

class FakeContext final : public SourceContext {
 public:
  bool push(const SensorRecord& r) override {
    std::lock_guard<std::mutex> l(m_);
    fixes_.push_back(r.gnss);
    return true;
  }
  void count_malformed(std::uint64_t n) override { malformed_ += n; }
  void advance_watermark(std::int64_t) override {}
  bool stop_requested() const override { return stop_; }
  bool lockstep() const override { return false; }
  std::uint16_t source_id() const override { return 3; }
  std::int64_t now_ns() const override { return monotonic_ns(); }

  std::vector<GnssFix> fixes() const {
    std::lock_guard<std::mutex> l(m_);
    return fixes_;
  }
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> malformed_{0};

 private:
  mutable std::mutex m_;
  std::vector<GnssFix> fixes_;
};

// The plugin, loaded the way the runtime loads it.
class Plugin {
 public:
  Plugin() {
    const char* dir = std::getenv("INSD_PLUGIN_PATH");
    if (dir == nullptr) throw std::runtime_error("INSD_PLUGIN_PATH is not set (run through ctest)");
    handle_ = dlopen((std::string(dir) + "/libinsd_gps_nmea.so").c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ == nullptr) throw std::runtime_error(dlerror());
    auto get = reinterpret_cast<const PluginDescriptor* (*)()>(dlsym(handle_, INSD_PLUGIN_DESCRIPTOR_SYMBOL));
    descriptor_ = get();
  }
  ~Plugin() { dlclose(handle_); }
  const PluginDescriptor& descriptor() const { return *descriptor_; }
  // A source configured with the plugin's declared defaults overridden by `overrides` (what the
  // runtime's validator does).
  Source* create(const toml::table& overrides, toml::table& storage) {
    for (std::size_t i = 0; i < descriptor_->options.size; ++i) {
      const OptionSpec& s = descriptor_->options.specs[i];
      auto parsed = toml::parse(std::string("v = ") + s.default_toml);
      storage.insert_or_assign(s.key, *parsed["v"].node());
    }
    for (auto&& [k, v] : overrides) storage.insert_or_assign(k, v);
    auto* source = static_cast<Source*>(descriptor_->create());
    const Status st = source->configure(PluginConfig{storage, "source[0] gps_nmea", "", {}});
    if (!st) {
      descriptor_->destroy(source);
      throw std::runtime_error(st.message());
    }
    return source;
  }
  void destroy(Source* s) { descriptor_->destroy(s); }

 private:
  void* handle_ = nullptr;
  const PluginDescriptor* descriptor_ = nullptr;
};

struct Pty {
  int master = -1;
  int slave = -1;
  std::string name;
  Pty() {
    char n[128];
    if (openpty(&master, &slave, n, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    name = n;
  }
  ~Pty() { close_all(); }
  void close_all() {
    if (slave >= 0) ::close(slave);
    if (master >= 0) ::close(master);
    slave = master = -1;
  }
};

struct Line {
  std::int64_t t_ns;
  std::string sentence;
};

// The first `seconds` of a nav data set's NMEA log.
std::vector<Line> capture(const std::string& dataset, double seconds) {
  std::vector<Line> out;
  for (const auto& l : testing::read_lines(testing::data_dir() + "/nav/" + dataset + "/gnss0/nmea.log")) {
    const auto comma = l.find(',');
    const std::int64_t t = std::stoll(l.substr(0, comma));
    if (t > static_cast<std::int64_t>(seconds * 1e9)) break;
    out.push_back({t, l.substr(comma + 1)});
  }
  return out;
}

// How long a test waits for something the plugin does on its own thread: a deadline, not a
// pause (every wait returns as soon as its condition holds), so it can be far longer than the
// plugin needs on an idle machine without slowing the test; a loaded CI machine (two cores,
// sanitizers) can hold a thread off the CPU for hundreds of milliseconds.
constexpr std::int64_t kPatienceNs = 30'000'000'000;

// Waits until the plugin has read everything written to the pty; returns that time. The test
// polls its own descriptor of the slave, whose input queue the plugin's shares: Linux's n_tty
// poll first moves what the master wrote (queued to a worker) into that queue, then says whether
// any of it is still unread, so "not readable" means read by the plugin, not "not there yet".
std::int64_t wait_read(const Pty& pty) {
  const std::int64_t until = monotonic_ns() + kPatienceNs;
  pollfd unread{pty.slave, POLLIN, 0};
  while (::poll(&unread, 1, 0) == 1 && monotonic_ns() < until) std::this_thread::sleep_for(std::chrono::microseconds(200));
  EXPECT_EQ(::poll(&unread, 1, 0), 0) << "the plugin did not read the pty";
  return monotonic_ns();
}

struct Played {
  std::vector<std::int64_t> written;  // monotonic time each line's write began
  std::vector<std::int64_t> read;     // when the plugin was seen to have read it
};

// Writes the lines at their recorded pace (or later: each line only once the plugin has read the
// one before, so what it stamps is bracketed by `written` and `read`).
Played play(const Pty& pty, const std::vector<Line>& lines) {
  Played p;
  const std::int64_t start = monotonic_ns() + 20'000'000;
  for (const Line& l : lines) {
    const std::int64_t due = start + (l.t_ns - lines.front().t_ns);
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<std::int64_t>(0, due - monotonic_ns())));
    p.written.push_back(monotonic_ns());
    const std::string bytes = l.sentence + "\r\n";
    EXPECT_EQ(::write(pty.master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
    p.read.push_back(wait_read(pty));
  }
  return p;
}

std::vector<GnssFix> reference_fixes(const std::vector<Line>& lines) {
  FixAssembler a;
  std::vector<GnssFix> out;
  for (const Line& l : lines) {
    if (auto f = a.feed(l.sentence, l.t_ns)) out.push_back(*f);
  }
  if (auto f = a.poll(0, true)) out.push_back(*f);
  return out;
}

// Waits (kPatienceNs at most) until `done()` holds.
template <typename Done>
bool wait_until(Done done) {
  const std::int64_t until = monotonic_ns() + kPatienceNs;
  while (!done() && monotonic_ns() < until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return done();
}

bool wait_for_fixes(const FakeContext& ctx, std::size_t n) {
  return wait_until([&] { return ctx.fixes().size() >= n; });
}

// What spdlog's default logger says while it lives (the plugin logs from its own thread).
class LogCapture {
 public:
  LogCapture() : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(256)), previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink_));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  std::vector<std::string> lines() const { return sink_->last_formatted(); }
  int count(const std::string& text) const {
    int n = 0;
    for (const auto& l : lines()) n += l.find(text) != std::string::npos ? 1 : 0;
    return n;
  }
  bool contains(const std::string& text) const { return count(text) > 0; }
  bool wait_for(const std::string& text, int n = 1) const { return wait_until([&] { return count(text) >= n; }); }

 private:
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

// The plugin says "reading DEVICE" once it opened, configured and flushed the port (it drops
// what arrived before): only bytes written after that reach it.
bool wait_open(const LogCapture& log, const std::string& device) { return log.wait_for("reading " + device); }

struct Running {
  Plugin plugin;
  toml::table storage;
  Source* source = nullptr;
  FakeContext ctx;
  std::thread thread;
  Status result = Status::ok();
  explicit Running(const toml::table& overrides) {
    source = plugin.create(overrides, storage);
    thread = std::thread([this] { result = source->run(ctx); });
  }
  ~Running() {
    ctx.stop_ = true;
    thread.join();
    plugin.destroy(source);
  }
};

TEST(GpsNmeaPlugin, DeclaresItselfAsTheGpsNmeaSource) {
  Plugin p;
  EXPECT_EQ(p.descriptor().kind, PluginKind::kSource);
  EXPECT_STREQ(p.descriptor().name, "gps_nmea");
  EXPECT_EQ(p.descriptor().abi_version, kPluginAbiVersion);
}

TEST(GpsNmeaPlugin, ReadsAPseudoTerminalAtRealRateAndStampsFixesAtTheirFirstByte) {
  Pty pty;
  const auto lines = capture("navego_synthetic_adis16405", 2.0);  // 5 Hz: 10 epochs
  const auto expected = reference_fixes(lines);
  ASSERT_EQ(expected.size(), 10u);
  LogCapture log;
  // An epoch closes when the next one begins; the silence timeout (default 150 ms of wall clock,
  // which a loaded machine can put between this test's writes of one epoch's two sentences) is
  // assembler_test's, on given times.
  Running run(toml::table{{"device", pty.name}, {"baud", 57600}, {"epoch_timeout_ms", 1000.0}});
  ASSERT_TRUE(wait_open(log, pty.name));
  const Played played = play(pty, lines);
  ASSERT_TRUE(wait_for_fixes(run.ctx, expected.size()));
  const auto fixes = run.ctx.fixes();
  ASSERT_EQ(fixes.size(), expected.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    // Each epoch's first sentence is lines[2 i]; the fix is stamped when its first byte came in:
    // after the test wrote it, and no later than the plugin had read it, which play() waits for
    // before it writes the epoch's second sentence. A stamp at the epoch's close (its last
    // sentence, or the next epoch) would come after that, however loaded the machine.
    EXPECT_GE(fixes[i].t_ns, played.written[2 * i]);
    EXPECT_LE(fixes[i].t_ns, played.read[2 * i]) << "stamped after its first sentence was read, at fix " << i;
    EXPECT_EQ(fixes[i].source_id, 3);
    EXPECT_EQ(fixes[i].utc_ns, expected[i].utc_ns);
    EXPECT_EQ(fixes[i].lat_deg, expected[i].lat_deg);
    EXPECT_EQ(fixes[i].lon_deg, expected[i].lon_deg);
    EXPECT_EQ(fixes[i].speed_m_s, expected[i].speed_m_s);
    EXPECT_EQ(fixes[i].latency_ns, 50'000'000) << "latency_ms's default: the epoch before the first byte";
  }
  EXPECT_EQ(run.ctx.malformed_.load(), 0u);
}

TEST(GpsNmeaPlugin, DeclaresTheConfiguredReceiverLatencyOnEveryFix) {
  Pty pty;
  const auto lines = capture("navego_synthetic_adis16405", 1.0);
  LogCapture log;
  Running run(toml::table{{"device", pty.name}, {"baud", 57600}, {"latency_ms", 82.5}, {"epoch_timeout_ms", 1000.0}});
  ASSERT_TRUE(wait_open(log, pty.name));
  play(pty, lines);
  ASSERT_TRUE(wait_for_fixes(run.ctx, 4));
  for (const GnssFix& f : run.ctx.fixes()) EXPECT_EQ(f.latency_ns, 82'500'000);
}

TEST(GpsNmeaPlugin, CountsGarbageAndBadChecksumsAsMalformed) {
  Pty pty;
  LogCapture log;
  Running run(toml::table{{"device", pty.name}, {"baud", 9600}});
  ASSERT_TRUE(wait_open(log, pty.name));
  const std::string junk =
      "\xff\xfe noise\r\n$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48\r\n"
      "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n";
  ASSERT_EQ(::write(pty.master, junk.data(), junk.size()), static_cast<ssize_t>(junk.size()));
  ASSERT_TRUE(wait_for_fixes(run.ctx, 1));
  wait_until([&] { return run.ctx.malformed_.load() >= 2; });
  EXPECT_EQ(run.ctx.malformed_.load(), 2u);  // one garbage run, one checksum mismatch
}

TEST(GpsNmeaPlugin, SkipsASpaceBeforeAnRmcsDollarAndCountsItInItsStatistics) {
  // The same framing rule as insd-nmea and the nmea.log replay (tool_test, tests/replay): the
  // epoch keeps its RMC's speed and course, and the statistics line says what was skipped.
  const std::string capture = testing::data_dir() + "/nmea/gpsd/mtk-3329.log";
  const auto gpsd = testing::gpsd_rmc_tpvs(capture);
  ASSERT_EQ(gpsd.size(), 5u);
  LogCapture log;
  std::vector<GnssFix> fixes;
  {
    Pty pty;
    Running run(toml::table{{"device", pty.name}, {"baud", 57600}});
    ASSERT_TRUE(wait_open(log, pty.name));
    std::string bytes;
    for (const auto& l : testing::with_space_before_rmc(capture, 1)) bytes += l + "\r\n";
    ASSERT_EQ(::write(pty.master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
    ASSERT_TRUE(wait_for_fixes(run.ctx, 4));
    fixes = run.ctx.fixes();
  }  // stopped: the statistics line is logged
  const auto logged = log.lines();
  ASSERT_GE(fixes.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(fixes[i].flags & kGnssHasVelocity) << "fix " << i;
    EXPECT_NEAR(fixes[i].speed_m_s, std::stod(testing::json_member(gpsd[i], "speed")), 1e-3) << "fix " << i;
    EXPECT_NEAR(fixes[i].course_deg, std::stod(testing::json_member(gpsd[i], "track")), 1e-4) << "fix " << i;
  }
  bool said = false;
  for (const auto& l : logged) said |= l.find("1 byte(s) skipped before a start character (1 run(s))") != std::string::npos;
  EXPECT_TRUE(said) << "no statistics line with the skipped byte";
}

TEST(GpsNmeaPlugin, ReopensAPortThatDisappearedAndCarriesOn) {
  const auto dir = std::filesystem::temp_directory_path() / ("insd_gps_nmea_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto link = dir / "gps";
  auto repoint = [&](const std::string& target) {
    const auto tmp = dir / "gps.new";
    std::filesystem::remove(tmp);
    std::filesystem::create_symlink(target, tmp);
    std::filesystem::rename(tmp, link);  // atomic, like udev's by-id links
  };
  const auto lines = capture("gnss_ins_sim_mid_accuracy", 0.45);  // 10 Hz: 5 epochs
  ASSERT_EQ(lines.size(), 10u);
  {
    LogCapture log;
    auto first = std::make_unique<Pty>();
    repoint(first->name);
    Running run(toml::table{{"device", link.string()}, {"baud", 115200}, {"reopen_min_ms", 20.0}, {"reopen_max_ms", 100.0},
                            {"epoch_timeout_ms", 1000.0}});
    ASSERT_TRUE(wait_open(log, link.string()));
    play(*first, lines);
    ASSERT_TRUE(wait_for_fixes(run.ctx, 5));
    first.reset();  // the receiver is unplugged: its pty vanishes, and udev removes its link
    // (dangling, the link would point at a pty number the kernel hands to the next program that
    // opens a pty, another test running beside this one included)
    std::filesystem::remove(link);
    ASSERT_TRUE(log.wait_for("disappeared"));
    Pty second;  // plugged in again, under another name
    repoint(second.name);
    ASSERT_TRUE(log.wait_for(link.string() + " is back")) << "reopened with reopen_max_ms = 100";
    std::vector<Line> later = capture("gnss_ins_sim_mid_accuracy", 0.95);
    later.erase(later.begin(), later.begin() + 10);
    play(second, later);
    ASSERT_TRUE(wait_for_fixes(run.ctx, 10));
    const auto fixes = run.ctx.fixes();
    ASSERT_EQ(fixes.size(), 10u);
    for (std::size_t i = 1; i < fixes.size(); ++i) {
      EXPECT_EQ(fixes[i].utc_ns - fixes[i - 1].utc_ns, 100'000'000) << i;
    }
    EXPECT_TRUE(run.result.is_ok());
  }
  std::filesystem::remove_all(dir);
}

TEST(GpsNmeaPlugin, AcceptsChecksumlessSentencesOnlyWhenConfigured) {
  const std::string gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,\r\n";
  for (bool require : {true, false}) {
    Pty pty;
    LogCapture log;
    Running run(toml::table{{"device", pty.name}, {"require_checksum", require}});
    ASSERT_TRUE(wait_open(log, pty.name));
    ASSERT_EQ(::write(pty.master, gga.data(), gga.size()), static_cast<ssize_t>(gga.size()));
    // The one sentence ends as a fix (its epoch closed by silence) or as one malformed count.
    ASSERT_TRUE(wait_until([&] { return run.ctx.fixes().size() + run.ctx.malformed_.load() >= 1; }));
    EXPECT_EQ(run.ctx.fixes().size(), require ? 0u : 1u);
    EXPECT_EQ(run.ctx.malformed_.load(), require ? 1u : 0u);
  }
}

TEST(GpsNmeaPlugin, SaysOnceThatItCannotOpenTheDeviceWhileRetrying) {
  LogCapture log;
  {
    Running run(toml::table{{"device", "/nonexistent/ttyGPS"}, {"reopen_min_ms", 10.0}, {"reopen_max_ms", 20.0}});
    ASSERT_TRUE(log.wait_for("cannot open /nonexistent/ttyGPS"));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // ~15 more attempts (fewer on a loaded machine)
  }
  EXPECT_EQ(log.count("cannot open /nonexistent/ttyGPS"), 1);
}

TEST(GpsNmeaPlugin, RefusesAConfigurationItCannotHonour) {
  Plugin p;
  for (const toml::table& bad : {toml::table{{"baud", 12345}}, toml::table{{"mtk_rate_hz", 7}},
                                 toml::table{{"mtk_baud", 1000}}, toml::table{{"mtk_sentences", toml::array{"ZDA"}}}}) {
    toml::table storage;
    EXPECT_THROW(p.create(bad, storage), std::runtime_error);
  }
}

// Reads what the plugin writes to the receiver until `n` CR LF terminated commands arrived.
std::vector<std::string> read_commands(int fd, std::size_t n) {
  std::vector<std::string> out;
  std::string pending;
  const std::int64_t until = monotonic_ns() + kPatienceNs;
  while (out.size() < n && monotonic_ns() < until) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    char b[256];
    const ssize_t k = ::read(fd, b, sizeof b);
    if (k <= 0) continue;
    pending.append(b, static_cast<std::size_t>(k));
    for (std::size_t e; (e = pending.find("\r\n")) != std::string::npos;) {
      out.push_back(pending.substr(0, e));
      pending.erase(0, e + 2);
    }
  }
  return out;
}

TEST(GpsNmeaPlugin, SetsUpAMediaTekReceiverAndReportsItsAcknowledgements) {
  LogCapture log;
  {
    Pty pty;
    toml::array sentences{"RMC", "GGA"};
    // The acknowledgements come from this test's thread, which a loaded machine can hold off past
    // a receiver's few hundred milliseconds; the timeout itself is the next test's.
    Running run(toml::table{{"device", pty.name},
                            {"baud", 57600},
                            {"mtk_rate_hz", 5},
                            {"mtk_sentences", sentences},
                            {"mtk_ack_timeout_ms", 20000.0}});
    const auto commands = read_commands(pty.master, 2);
    // Byte for byte the commands of mtk_ls20031_notes.txt.
    ASSERT_EQ(commands.size(), 2u);
    EXPECT_EQ(commands[0], "$PMTK220,200*2C");
    EXPECT_EQ(commands[1], "$PMTK314,0,1,0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0*28");
    const std::string acks = nmea_command("PMTK001,220,3") + nmea_command("PMTK001,314,2");
    ASSERT_EQ(::write(pty.master, acks.data(), acks.size()), static_cast<ssize_t>(acks.size()));
    EXPECT_TRUE(log.wait_for("acknowledged PMTK220"));
    EXPECT_TRUE(log.wait_for("refused PMTK314: valid command, action failed"));
  }
}

TEST(GpsNmeaPlugin, ReportsACommandTheReceiverNeverAcknowledged) {
  LogCapture log;
  {
    Pty pty;
    Running run(toml::table{{"device", pty.name}, {"mtk_rate_hz", 10}, {"mtk_ack_timeout_ms", 100.0}});
    EXPECT_EQ(read_commands(pty.master, 1).at(0), "$PMTK220,100*2F");
    EXPECT_TRUE(log.wait_for("no acknowledgement of PMTK220"));
  }
}

}  // namespace
}  // namespace insd::nmea
