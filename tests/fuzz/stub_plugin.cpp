// Stand-ins for the real plugins, for the config fuzz target: each is a libinsd_<name>.so that
// declares the real plugin's option table (from that plugin's header) but does nothing, so the
// fuzzer can load "plugins" and validate their tables exactly as `insd --check-config` does
// without building the real ones (DDS, Eigen-heavy estimators) under clang. The estimators'
// tables are not in headers; their stand-ins declare the every-type table of fuzz_options.hpp.
// INSD_STUB picks which one this build is (tests/fuzz/CMakeLists.txt builds one per name).
#include "insd/plugin.hpp"

#define INSD_STUB_SOURCE 1
#define INSD_STUB_ESTIMATOR 2
#define INSD_STUB_SINK 3

#if INSD_STUB == 1
#include "insd/sim/sim_options.hpp"
#define STUB_KIND INSD_STUB_SOURCE
#define STUB_NAME "sim"
#define STUB_TABLE insd::sim::kSimOptions
#elif INSD_STUB == 2
#include "insd/replay/replay_options.hpp"
#define STUB_KIND INSD_STUB_SOURCE
#define STUB_NAME "replay"
#define STUB_TABLE insd::replay::kReplayOptions
#elif INSD_STUB == 3
#include "insd/imu_io/can_config.hpp"
#define STUB_KIND INSD_STUB_SOURCE
#define STUB_NAME "imu_can"
#define STUB_TABLE insd::imu_io::kCanSourceOptions
#elif INSD_STUB == 4
#include "insd/imu_io/i2c_config.hpp"
#define STUB_KIND INSD_STUB_SOURCE
#define STUB_NAME "imu_i2c"
#define STUB_TABLE insd::imu_io::kI2cSourceOptions
#elif INSD_STUB == 5
#include "fuzz_options.hpp"
#define STUB_KIND INSD_STUB_ESTIMATOR
#define STUB_NAME "ekf"
#define STUB_TABLE insd::fuzz::kEveryOption
#elif INSD_STUB == 6
#include "fuzz_options.hpp"
#define STUB_KIND INSD_STUB_ESTIMATOR
#define STUB_NAME "complementary"
#define STUB_TABLE insd::fuzz::kLeafOptions
#elif INSD_STUB == 7
#include "insd/console/console_sink.hpp"
#define STUB_KIND INSD_STUB_SINK
#define STUB_NAME "console"
#define STUB_TABLE insd::console::kConsoleOptions
#elif INSD_STUB == 8
#include "insd/recorder/recorder_sink.hpp"
#define STUB_KIND INSD_STUB_SINK
#define STUB_NAME "recorder"
#define STUB_TABLE insd::recorder::kRecorderOptions
#elif INSD_STUB == 9
#include "insd/dds/sink_options.hpp"
#define STUB_KIND INSD_STUB_SINK
#define STUB_NAME "dds"
#define STUB_TABLE insd::dds::kSinkOptions
#else
#error "INSD_STUB must be 1..9"
#endif

namespace {

class StubSource final : public insd::Source {
 public:
  insd::Status configure(const insd::PluginConfig&) override { return insd::Status::ok(); }
  insd::Status run(insd::SourceContext&) override { return insd::Status::ok(); }
};

class StubEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig&) override { return insd::Status::ok(); }
  void on_imu(const insd::ImuSample&) override {}
  void on_mag(const insd::MagSample&) override {}
  void on_gnss(const insd::GnssFix&) override {}
  void output(insd::NavState&) const override {}
  void reinitialise(const insd::NavState&) override {}
};

class StubSink final : public insd::Sink {
 public:
  insd::Status configure(const insd::PluginConfig&) override { return insd::Status::ok(); }
  std::uint32_t wanted_kinds() const override { return 0; }
  insd::Status start() override { return insd::Status::ok(); }
  void consume(const insd::OutputRecord&) override {}
};

}  // namespace

#if STUB_KIND == INSD_STUB_SOURCE
INSD_REGISTER_PLUGIN(kSource, StubSource, STUB_NAME, "fuzz", "option-table stand-in", STUB_TABLE)
#elif STUB_KIND == INSD_STUB_ESTIMATOR
INSD_REGISTER_PLUGIN(kEstimator, StubEstimator, STUB_NAME, "fuzz", "option-table stand-in", STUB_TABLE)
#else
INSD_REGISTER_PLUGIN(kSink, StubSink, STUB_NAME, "fuzz", "option-table stand-in", STUB_TABLE)
#endif
