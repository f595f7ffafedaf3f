// The web sink through the insd binary: a simulated robot in real time, the recorder and the web
// sink (port 0) side by side; each case runs a Node.js script against the live service (Foxglove's
// client, hostile clients, headless Chromium on the dashboard), then, after insd has exited, the
// script's check of what it saw against the recording of the same run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "../e2e/run_process.hpp"

namespace {

using insd::test::run_process;

const std::string kNodeDir = INSD_WEB_NODE_DIR;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A running insd whose output goes to a file, so the test can read its address while it runs.
// The test stops it (SIGINT, insd's clean stop) once its client is done and the run has lasted
// run_s since it listened: a fixed --duration counted from the spawn would give the client
// whatever its own start-up (Node.js, Chromium) and insd's left of it, which on a loaded machine
// can be nothing. --duration only bounds a run whose test hangs.
class LiveInsd {
 public:
  // client_queue_kb: the default 1 MiB, or less where a stalled client must be dropped quickly.
  LiveInsd(const std::string& name, double run_s, int client_queue_kb = 1024) : run_s_(run_s) {
    dir_ = std::filesystem::temp_directory_path() / ("insd_web_" + name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    recording_ = (dir_ / "rec").string();
    const std::string config = (dir_ / "sim-web.toml").string();
    std::ofstream(config) << "[runtime]\nrate_hz = 100\ndiagnostics_period_s = 1.0\n"
                             "[[source]]\nplugin = \"sim\"\nname = \"sim\"\nspeed = 1.0\nrandom_seed = 1\n"
                             "course = [\n  { kind = \"stop\", duration_s = 1.5 },\n"
                             "  { kind = \"straight\", duration_s = 6.0, speed_m_s = 2.0 },\n"
                             "  { kind = \"turn\", duration_s = 8.0, yaw_rate_deg_s = 20.0 },\n]\n"
                             "[estimator]\nprimary = \"ekf\"\nfallback = \"complementary\"\nvehicle = \"ground\"\n"
                             "[[sink]]\nplugin = \"recorder\"\npath = \"" << recording_ << "\"\n"
                             "[[sink]]\nplugin = \"web\"\nport = 0\nmax_clients = 64\nclient_queue_kb = " << client_queue_kb << "\n";
    chmod(config.c_str(), 0644);
    log_ = (dir_ / "insd.log").string();
    std::vector<std::string> argv = insd::test::exec_wrapper();
    for (const std::string& a : {insd::test::insd_binary(), std::string("--config"), config, std::string("--duration"),
                                 std::to_string(kBoundS)})
      argv.push_back(a);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
    // The sink logs its address once it listens: http://HOST:PORT/ (a deadline, not a pause).
    const std::regex address(R"(dashboard at (http://[0-9.]+:([0-9]+)/))");
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (pid_ > 0 && http_.empty() && std::chrono::steady_clock::now() < give_up) {
      std::smatch m;
      const std::string text = slurp(log_);
      if (std::regex_search(text, m, address)) {
        http_ = m[1];
        ws_ = "ws://" + http_.substr(7, http_.size() - 8);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
    listening_ = std::chrono::steady_clock::now();
  }
  ~LiveInsd() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGTERM);
      wait();
    }
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir_);  // kept to look at when it failed
  }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  // Stops insd once it has run run_s since it listened (what the checks count on), then waits.
  int stop() {
    std::this_thread::sleep_until(listening_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                   std::chrono::duration<double>(run_s_)));
    kill(pid_, SIGINT);
    return wait();
  }
  pid_t pid() const { return pid_; }
  const std::string& http() const { return http_; }
  const std::string& ws() const { return ws_; }
  const std::string& recording() const { return recording_; }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string log() const { return slurp(log_); }

 private:
  static constexpr double kBoundS = 300.0;
  std::filesystem::path dir_;
  std::string recording_, log_, http_, ws_;
  double run_s_;
  std::chrono::steady_clock::time_point listening_;
  pid_t pid_ = -1;
  bool reaped_ = false;
};

insd::test::ProcessResult node(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> argv{INSD_NODE, kNodeDir + "/" + script};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(WebSink, FoxgloveClientDecodesEveryChannelAsRecorded) {
  LiveInsd insd("foxglove", 6.0);
  ASSERT_FALSE(insd.ws().empty()) << insd.log();
  const auto collected = node("foxglove_client.mjs", {"collect", insd.ws(), insd.file("client.json"), "3"});
  EXPECT_EQ(collected.exit_code, 0) << collected.output;
  ASSERT_EQ(insd.stop(), 0) << insd.log();
  const auto checked = node("foxglove_client.mjs", {"check", insd.file("client.json"), insd.recording()});
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
  std::cout << collected.output << checked.output;
}

TEST(WebSink, HostileClientsCostOnlyThemselves) {
  LiveInsd insd("robustness", 10.0, 256);
  ASSERT_FALSE(insd.ws().empty()) << insd.log();
  const auto abused = node("robustness.mjs", {"abuse", insd.ws(), insd.file("witness.txt")});
  EXPECT_EQ(abused.exit_code, 0) << abused.output;
  ASSERT_EQ(insd.stop(), 0) << insd.log();
  const auto checked = node("robustness.mjs", {"check", insd.recording(), insd.file("witness.txt")});
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
  std::cout << abused.output << checked.output;
  // Each kind of refusal is logged once, however often it happened.
  const std::string log = insd.log();
  for (const char* kind : {"frame it may not", "which does not exist", "max_clients (64) are connected",
                           "did not read its messages fast enough", "a client request was refused",
                           "a malformed HTTP request was refused"})
    EXPECT_EQ(count(log, kind), 1u) << kind << "\n" << log;
  EXPECT_EQ(count(log, "unbalanced"), 0u) << log;
}

TEST(WebSink, DashboardShowsTheRunInChromium) {
  LiveInsd insd("dashboard", 9.0);
  ASSERT_FALSE(insd.http().empty()) << insd.log();
  const std::string screenshot = std::string(INSD_WEB_ARTIFACTS) + "/dashboard.png";
  setenv("CHROMIUM", INSD_CHROMIUM, 1);
  // The page must show that insd stopped: the view stops it (SIGINT) once it has its screenshot.
  const auto viewed = node("dashboard_check.mjs",
                           {"view", insd.http(), insd.file("dashboard.json"), screenshot, std::to_string(insd.pid())});
  EXPECT_EQ(viewed.exit_code, 0) << viewed.output;
  if (viewed.exit_code != 0) kill(insd.pid(), SIGINT);
  ASSERT_EQ(insd.wait(), 0) << insd.log();
  const auto checked = node("dashboard_check.mjs", {"check", insd.file("dashboard.json"), insd.recording()});
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
  EXPECT_TRUE(std::filesystem::file_size(screenshot) > 10000) << screenshot;
  std::cout << checked.output << "screenshot: " << screenshot << "\n";
}

}  // namespace
