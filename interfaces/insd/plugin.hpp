// The plugin contract between the insd runtime and its plugins: sources, estimators and sinks.
//
// Lifecycle, in this order, each step able to fail with a reason (a Status):
//   create (factory; no threads, no devices) -> configure(options) -> run/start -> stop -> destroy.
// There are no other states: no pause, no cleanup-and-reconfigure; a new configuration (SIGHUP)
// creates new estimator instances rather than re-configuring the running ones.
//
// Threads:
//   - Source::run() runs on the source's own thread, owned by the runtime.
//   - Estimator methods run on the real-time estimator thread: after configure() they must not
//     allocate, lock, block or log (health goes into NavState flags instead).
//   - Sink::consume() runs on the sink's own thread, draining its ring; it may block or do I/O,
//     which never stalls the estimator (a full sink ring drops and counts).
//
// Options: the runtime validates a plugin's config table against its declared OptionSpec table
// (options.hpp) and fills in the defaults before configure(), so a plugin reads its keys without
// re-checking types or ranges, through the typed view of option_view.hpp:
// `insd::Options(cfg.options, kOptions).number("rate_hz")`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include <toml++/toml.h>

#include "insd/options.hpp"
#include "insd/records.hpp"
#include "insd/site_info.hpp"
#include "insd/state.hpp"
#include "insd/status.hpp"

namespace insd {

// Bumped whenever records.hpp, options.hpp, site_info.hpp, status.hpp or this file change in a
// way that breaks binaries.
// 2: Estimator::export_state / import_state (state.hpp) added to the vtable.
// 3: GnssFix::vel_down_m_s (records.hpp): every GnssFix field after `course_deg` moved.
// 4: BaroSample and RecordKind::kBaro (records.hpp) in the record unions; Estimator::on_baro in
//    the vtable (after on_gnss, so every later virtual moved); SiteInfo::vehicle (a field
//    appended to SiteInfo, which PluginConfig carries by value).
// 5: NavState gains alt_msl_m, height_above_takeoff_m (+ variance), wind_ned_m_s and reset_counter
//    (records.hpp): every later NavState field moved.
// 6: GnssFix::latency_ns; NavState gains odom_ned_m / odom_var_m2 (the local position) and
//    alignment / alignment_wait; SiteInfo gains imu_model and the GNSS error's Gauss-Markov
//    tau and sigma.
inline constexpr std::uint32_t kPluginAbiVersion = 6;

struct PluginConfig {
  const toml::table& options;     // validated, defaults filled in
  std::string_view instance_name; // e.g. "source[0] sim" (for messages)
  std::string_view config_path;   // the TOML file it came from ("" when built in code)
  SiteInfo site;                  // for estimators: where the sensors are
};

// ---------------------------------------------------------------------------------------------
// Sources

// Given by the runtime to a running source.
class SourceContext {
 public:
  virtual ~SourceContext() = default;
  // Hand a record to the estimator stage. Real-time mode: never blocks; returns false when the ring
  // is full (the record is dropped and counted). Lockstep mode: waits for ring space and returns
  // false only when the service is stopping. Records must be pushed in timestamp order.
  virtual bool push(const SensorRecord& record) = 0;
  // Count a record the source rejected (corrupt frame, bad checksum): shown in the diagnostics.
  virtual void count_malformed(std::uint64_t n = 1) = 0;
  // Tell lockstep that this source has no record older than t_ns still to come (for sources
  // whose records are sparse; push() advances it too).
  virtual void advance_watermark(std::int64_t t_ns) = 0;
  virtual bool stop_requested() const = 0;
  virtual bool lockstep() const = 0;
  virtual std::uint16_t source_id() const = 0;
  virtual std::int64_t now_ns() const = 0;  // CLOCK_MONOTONIC
};

class Source {
 public:
  virtual ~Source() = default;
  // Read options; open nothing, start nothing.
  virtual Status configure(const PluginConfig& config) = 0;
  // True when the source can produce data as fast as the consumer takes it (simulator, replay at
  // "max"): when every source says so, the runtime runs in lockstep on the data's clock.
  virtual bool as_fast_as_possible() const { return false; }
  virtual SiteInfo site_info() const { return {}; }
  // Open the device and produce records until ctx.stop_requested() (return ok) or the data is
  // exhausted (return ok: the source is finished) or a fatal error (return the error).
  virtual Status run(SourceContext& ctx) = 0;
};

// ---------------------------------------------------------------------------------------------
// Estimators

class Estimator {
 public:
  virtual ~Estimator() = default;
  // Read options and allocate everything the estimator will ever need.
  virtual Status configure(const PluginConfig& config) = 0;
  // Real-time from here on: no allocation, locks, blocking or logging.
  virtual void on_imu(const ImuSample& sample) = 0;
  virtual void on_mag(const MagSample& sample) = 0;
  virtual void on_gnss(const GnssFix& fix) = 0;
  // A barometer's reading. Optional: estimators that do not fuse pressure keep the no-op.
  virtual void on_baro(const BaroSample& sample) { (void)sample; }
  // The current estimate, including health flags and variances.
  virtual void output(NavState& out) const = 0;
  // Forget everything and start again from another estimate (failover recovery).
  virtual void reinitialise(const NavState& from) = 0;
  // State persistence across restarts (state.hpp). Both optional: the defaults keep nothing.
  // export_state: on the estimator thread every cycle, so cheap and real-time (a few copies);
  // fills what has been learnt so far and returns false while nothing is worth keeping yet.
  virtual bool export_state(EstimatorState& out) const {
    (void)out;
    return false;
  }
  // After configure(), before the first sample: start from a state saved by an earlier run of
  // the same plugin on the same IMU (the runtime checks that). Returns false when refused.
  virtual bool import_state(const EstimatorState& saved) {
    (void)saved;
    return false;
  }
};

// ---------------------------------------------------------------------------------------------
// Sinks

class Sink {
 public:
  virtual ~Sink() = default;
  virtual Status configure(const PluginConfig& config) = 0;
  // Which record kinds to forward to this sink: a mask of kind_bit(RecordKind::...).
  virtual std::uint32_t wanted_kinds() const = 0;
  // On the sink thread, before the first record: open files, sockets, DDS participants.
  virtual Status start() = 0;
  virtual void consume(const OutputRecord& record) = 0;
  // Called when the ring is empty for a while and at shutdown: write out buffered data.
  virtual void flush() {}
  virtual void stop() {}
};

// ---------------------------------------------------------------------------------------------
// Registration

enum class PluginKind : std::uint32_t { kSource = 1, kEstimator = 2, kSink = 3 };

struct PluginDescriptor {
  std::uint32_t abi_version;
  PluginKind kind;
  const char* name;
  const char* version;
  const char* description;  // one line
  OptionTable options;
  void* (*create)();         // returns a new Source*, Estimator* or Sink* by kind
  void (*destroy)(void*);
};

template <PluginKind K> struct PluginBase;
template <> struct PluginBase<PluginKind::kSource> { using type = Source; };
template <> struct PluginBase<PluginKind::kEstimator> { using type = Estimator; };
template <> struct PluginBase<PluginKind::kSink> { using type = Sink; };

}  // namespace insd

// Symbols every plugin library exports. The loader reads `insd_plugin_abi_version` (plain data)
// before calling any plugin function, so a mismatched plugin is refused without running it.
#define INSD_PLUGIN_ABI_SYMBOL "insd_plugin_abi_version"
#define INSD_PLUGIN_DESCRIPTOR_SYMBOL "insd_plugin_descriptor"

// INSD_REGISTER_PLUGIN(kSource, SimSource, "sim", "1.0", "simulated ground robot", kOptions)
#define INSD_REGISTER_PLUGIN(KIND, CLASS, NAME, VERSION, DESCRIPTION, OPTIONS)                   \
  static_assert(std::is_base_of_v<::insd::PluginBase<::insd::PluginKind::KIND>::type, CLASS>,   \
                #CLASS " does not implement the interface of its plugin kind");                \
  extern "C" __attribute__((visibility("default")))                                             \
  const std::uint32_t insd_plugin_abi_version = ::insd::kPluginAbiVersion;                     \
  extern "C" __attribute__((visibility("default")))                                             \
  const ::insd::PluginDescriptor* insd_plugin_descriptor() {                                    \
    static const ::insd::PluginDescriptor d{                                                    \
        ::insd::kPluginAbiVersion,                                                              \
        ::insd::PluginKind::KIND,                                                               \
        NAME,                                                                                   \
        VERSION,                                                                                \
        DESCRIPTION,                                                                            \
        ::insd::options_of(OPTIONS),                                                            \
        []() -> void* {                                                                         \
          return static_cast<::insd::PluginBase<::insd::PluginKind::KIND>::type*>(new CLASS()); \
        },                                                                                      \
        [](void* p) { delete static_cast<::insd::PluginBase<::insd::PluginKind::KIND>::type*>(p); }}; \
    return &d;                                                                                  \
  }
