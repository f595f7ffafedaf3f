// A restart in flight: the service learns its biases, stops cleanly (saving them), and the next
// run starts from them instead of zero. Bad state files are refused with a message naming them
// and the service runs cold, as without one.
//
// In-process, real plugins (sim, ekf, complementary) in lockstep, so every run is deterministic:
// the same random_seed gives the same gyro bias in every run, as the same IMU would.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include "../eval/temp_dir.hpp"
#include "insd/config/service_config.hpp"
#include "insd/core/service.hpp"
#include "insd/core/state_store.hpp"
#include "insd/eval/attitude_error.hpp"
#include "insd/navmath/rotation.hpp"

using namespace insd;
using insd::test::TempDir;

namespace {

class CaptureSink final : public Sink {
 public:
  Status configure(const PluginConfig&) override { return Status::ok(); }
  std::uint32_t wanted_kinds() const override { return kind_bit(RecordKind::kNav) | kind_bit(RecordKind::kTruth); }
  Status start() override { return Status::ok(); }
  void consume(const OutputRecord& r) override {
    if (r.kind == RecordKind::kNav) nav.push_back(r.nav);
    if (r.kind == RecordKind::kTruth) truth[r.truth.t_ns] = r.truth.q_nb;
  }
  std::vector<NavState> nav;
  std::map<std::int64_t, Quat> truth;
};

class MessageSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::vector<std::string> messages;
  bool any(const std::string& a, const std::string& b) const {
    for (const auto& m : messages)
      if (m.find(a) != std::string::npos && m.find(b) != std::string::npos) return true;
    return false;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    messages.emplace_back(msg.payload.data(), msg.payload.size());
  }
  void flush_() override {}
};

struct ServiceRun {
  std::vector<NavState> nav;
  std::map<std::int64_t, Quat> truth;
  std::vector<std::string> log;
  int exit_code = -1;
  bool logged(const std::string& a, const std::string& b) const {
    for (const auto& m : log)
      if (m.find(a) != std::string::npos && m.find(b) != std::string::npos) return true;
    return false;
  }
};

struct RunSetup {
  std::string state_file;
  double duration_s = 4.0;  // enough for the refusal tests; the accuracy ones ask for more
  std::string source_name = "imu";
  std::string primary = "ekf";
  std::string fallback = "complementary";
};

std::string config_text(const RunSetup& s) {
  std::ostringstream t;
  t << "[runtime]\nlock_memory = false\nstate_file = \"" << s.state_file << "\"\n"
    << "[[source]]\nplugin = \"sim\"\nname = \"" << s.source_name << "\"\nspeed = \"max\"\n"
    << "duration_s = " << s.duration_s << "\nrandom_seed = 7\ngps_enabled = false\n"
    << "gyro_bias_sigma_deg_s = 1.0\n"
    << "[estimator]\nprimary = \"" << s.primary << "\"\nfallback = \"" << s.fallback << "\"\n";
  if (s.primary == "ekf") t << "[estimator.ekf]\nposition_model = \"none\"\n";
  return t.str();
}

ServiceRun run_service(const RunSetup& s) {
  auto messages = std::make_shared<MessageSink>();
  spdlog::default_logger()->sinks().push_back(messages);
  ServiceRun out;
  {
    loader::PluginLoader loader;
    config::LoadResult cfg = config::parse_service_config(config_text(s), "restart.toml", loader);
    EXPECT_TRUE(cfg.config.has_value()) << config::format_issues(cfg.issues);
    if (cfg.config) {
      core::Service service(std::move(*cfg.config), loader);
      auto sink = std::make_unique<CaptureSink>();
      CaptureSink* capture = sink.get();
      service.add_sink("capture", std::move(sink), 1 << 14);
      Status st = service.build();
      EXPECT_TRUE(st.is_ok()) << st.message();
      if (st) st = service.start();
      EXPECT_TRUE(st.is_ok()) << st.message();
      if (st) out.exit_code = service.run_until_stopped(0.0);
      out.nav = capture->nav;
      out.truth = capture->truth;
    }
  }
  auto& sinks = spdlog::default_logger()->sinks();
  sinks.erase(std::remove(sinks.begin(), sinks.end(), messages), sinks.end());
  out.log = messages->messages;
  return out;
}

// Mean inclination (tilt) error (deg, as BROAD defines it) of the published estimate over
// [from_s, to_s) of the run.
double mean_inclination_error_deg(const ServiceRun& r, double from_s, double to_s) {
  if (r.nav.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::int64_t t0 = r.nav.front().t_ns;
  double sum = 0.0;
  int n = 0;
  for (const NavState& nav : r.nav) {
    const double t = static_cast<double>(nav.t_ns - t0) * 1e-9;
    if (t < from_s || t >= to_s) continue;
    const auto it = r.truth.find(nav.t_ns);
    if (it == r.truth.end()) continue;
    sum += eval::broad_attitude_error(navmath::to_eigen(nav.q_nb), navmath::to_eigen(it->second)).inclination_rad;
    ++n;
  }
  return n > 0 ? sum / n * 180.0 / M_PI : std::numeric_limits<double>::quiet_NaN();
}

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
double distance(const Vec3& a, const Vec3& b) { return norm({a[0] - b[0], a[1] - b[1], a[2] - b[2]}); }

Vec3 saved_bias(const std::string& path, const std::string& plugin) {
  core::StateFile f;
  EXPECT_EQ(core::read_state_file(path, f), "");
  std::string why;
  const core::SavedEstimator* e = core::find_saved(f, plugin, "1.0", why);
  EXPECT_NE(e, nullptr) << why;
  return e ? e->state.gyro_bias_rad_s : Vec3{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
}

// The first run learns the biases and leaves them in the file (once, for every test).
class Restart : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    learnt_file_ = (dir_->path() / "learnt.bin").string();
    RunSetup s;
    s.state_file = learnt_file_;
    s.duration_s = 60.0;
    const ServiceRun first = run_service(s);
    ASSERT_EQ(first.exit_code, 0);
    cold_ = new ServiceRun(run_service(RunSetup{(dir_->path() / "cold.bin").string(), 10.0}));
  }
  static void TearDownTestSuite() {
    delete cold_;
    delete dir_;
  }
  // A copy of the learnt file to spoil.
  std::string copy_of_learnt(const char* name, mode_t mode = 0600) const {
    const std::string path = (dir_->path() / name).string();
    std::ifstream in(learnt_file_, std::ios::binary);
    std::ofstream(path, std::ios::binary) << in.rdbuf();
    chmod(path.c_str(), mode);
    return path;
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static void write(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  }
  // A refused file: message naming it, the service runs and publishes, and starts from zero bias.
  static void expect_refused_and_cold(const ServiceRun& r, const std::string& path, const std::string& reason) {
    EXPECT_EQ(r.exit_code, 0);
    ASSERT_FALSE(r.nav.empty());
    EXPECT_TRUE(r.logged(path, reason)) << "no message naming " << path << " with '" << reason << "'";
    EXPECT_LT(norm(r.nav.front().gyro_bias_rad_s), 1e-3);
  }

  static TempDir* dir_;
  static std::string learnt_file_;
  static ServiceRun* cold_;
};
TempDir* Restart::dir_ = nullptr;
std::string Restart::learnt_file_;
ServiceRun* Restart::cold_ = nullptr;

}  // namespace

TEST_F(Restart, CleanExitSavesTheLearntBiasOfBothEstimators) {
  const Vec3 ekf = saved_bias(learnt_file_, "ekf");
  const Vec3 comp = saved_bias(learnt_file_, "complementary");
  // The simulated IMU's bias is about 1 deg/s per axis: both filters learnt something of that
  // size, and the same thing.
  EXPECT_GT(norm(ekf), 0.2 * M_PI / 180.0);
  EXPECT_LT(distance(ekf, comp), 0.5 * norm(ekf));
}

TEST_F(Restart, RestartedEstimatorStartsFromTheSavedBiasAndIsMoreAccurate) {
  const Vec3 learnt = saved_bias(learnt_file_, "ekf");
  const std::string path = copy_of_learnt("warm.bin");
  const ServiceRun warm = run_service(RunSetup{path, 10.0});
  ASSERT_EQ(warm.exit_code, 0);
  ASSERT_FALSE(warm.nav.empty());
  EXPECT_TRUE(warm.logged(path, "starts from its state"));
  // One cycle of updates after the start: still the saved value, to a few percent.
  EXPECT_LT(distance(warm.nav.front().gyro_bias_rad_s, learnt), 0.05 * norm(learnt));
  EXPECT_LT(norm(cold_->nav.front().gyro_bias_rad_s), 1e-3);  // a cold start begins at zero
  // Tilt: what a gyro bias spoils while the accelerometer correction is still pulling it back.
  // (Heading is dominated here by the simulated magnetometer's uncalibrated hard/soft iron.)
  const double warm_err = mean_inclination_error_deg(warm, 0.5, 8.0);
  const double cold_err = mean_inclination_error_deg(*cold_, 0.5, 8.0);
  RecordProperty("warm_inclination_error_deg", std::to_string(warm_err));
  RecordProperty("cold_inclination_error_deg", std::to_string(cold_err));
  std::printf("mean inclination error over the first 8 s: cold start %.3f deg, from the saved state %.3f deg\n",
              cold_err, warm_err);
  EXPECT_LT(warm_err, 0.7 * cold_err);
}

TEST_F(Restart, CorruptFileIsRefusedAndTheServiceRunsCold) {
  const std::string path = copy_of_learnt("corrupt.bin");
  std::string bytes = read(path);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x55);
  write(path, bytes);
  expect_refused_and_cold(run_service(RunSetup{path}), path, "checksum");
}

TEST_F(Restart, TruncatedFileIsRefusedAndTheServiceRunsCold) {
  const std::string path = copy_of_learnt("truncated.bin");
  write(path, read(path).substr(0, 100));
  expect_refused_and_cold(run_service(RunSetup{path}), path, "truncated");
}

TEST_F(Restart, StateOfAnotherImuIsRefused) {
  const std::string path = copy_of_learnt("other_imu.bin");
  RunSetup s{path};
  s.source_name = "imu2";
  expect_refused_and_cold(run_service(s), path, "saved for IMU source");
}

TEST_F(Restart, StateOfAnotherEstimatorIsNotApplied) {
  const std::string path = copy_of_learnt("other_plugin.bin");
  // Saved by ekf + complementary; now complementary is alone and primary, and the ekf state is
  // not given to it: only the entry of the same plugin is.
  RunSetup s{path};
  s.primary = "complementary";
  s.fallback = "";
  const ServiceRun r = run_service(s);
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_FALSE(r.nav.empty());
  const Vec3 comp = saved_bias(learnt_file_, "complementary");
  EXPECT_LT(distance(r.nav.front().gyro_bias_rad_s, comp), 0.05 * norm(comp));
}

TEST_F(Restart, WritableByOthersIsRefused) {
  const std::string path = copy_of_learnt("world_writable.bin", 0666);
  expect_refused_and_cold(run_service(RunSetup{path}), path, "writable by group or others");
}

TEST_F(Restart, NotAStateFileIsRefused) {
  const std::string path = copy_of_learnt("garbage.bin");
  write(path, "[runtime]\nrate_hz = 100\n");
  expect_refused_and_cold(run_service(RunSetup{path}), path, "not an insd state file");
}

TEST_F(Restart, NoFileYetStartsColdAndCreatesIt) {
  const std::string path = (dir_->path() / "first_boot.bin").string();
  const ServiceRun r = run_service(RunSetup{path});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.logged(path, "none yet"));
  core::StateFile f;
  EXPECT_EQ(core::read_state_file(path, f), "");
  EXPECT_EQ(f.estimators.size(), 2u);
}
