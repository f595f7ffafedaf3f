// The recorder on a full disk: a write error is reported once per file, the sink goes on
// (rows dropped and counted), and every file it wrote ends on a complete row.
//
// The full disk is a file size limit (RLIMIT_FSIZE, SIGXFSZ ignored so the write fails with
// EFBIG instead of killing us), set in a forked child so the test process keeps its own limits;
// and /dev/full, which fails every write with ENOSPC.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include "../eval/temp_dir.hpp"
#include "../support/output_record.hpp"
#include "insd/recorder/csv_writer.hpp"
#include "insd/recorder/recorder_sink.hpp"

namespace insd::recorder {
namespace {

using test::read_text;
using test::TempDir;

// Keeps every log message, to count the reports.
class MessageSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::vector<std::string> messages;

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    messages.emplace_back(msg.payload.data(), msg.payload.size());
  }
  void flush_() override {}
};

// Every line has the header's number of fields, and the file ends on a newline.
void expect_whole_csv(const std::filesystem::path& p) {
  const std::string text = read_text(p);
  if (text.empty()) return;  // nothing reached the disk: an empty file is a valid one too
  ASSERT_EQ(text.back(), '\n') << p << " ends in the middle of a row";
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), fields) << p << " row " << rows << ": " << line;
  }
}

OutputRecord imu_record(std::uint64_t i) {
  ImuSample imu{};
  imu.t_ns = static_cast<std::int64_t>(1'000'000'000 + i * 10'000'000);
  imu.counter = static_cast<std::uint32_t>(i);
  imu.gyro_rad_s = {0.001 * static_cast<double>(i), -0.02, 0.123456789};
  imu.accel_m_s2 = {0.1, -0.2, -9.80665};
  imu.flags = kImuGyroValid | kImuAccelValid;
  return test::output_of(imu);
}

OutputRecord nav_record(std::uint64_t i) {
  NavState nav{};
  nav.t_ns = static_cast<std::int64_t>(1'000'000'000 + i * 10'000'000);
  nav.q_nb = {0.9, 0.1, 0.2, 0.3};
  nav.euler_rad = {0.01, 0.02, 0.03};
  return test::output_of(nav);
}

struct ChildReport {
  std::uint64_t dropped = 0;
  std::uint64_t reports = 0;       // "cannot write" messages
  std::uint64_t named_reports = 0; // ... naming a file of the recording
  bool ran = false;
};

// Records `n` IMU + nav rows under a file size limit in a child; reports back through a pipe.
ChildReport record_under_limit(const std::filesystem::path& dir, rlim_t limit_bytes, std::uint64_t n) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{limit_bytes, limit_bytes};
    setrlimit(RLIMIT_FSIZE, &lim);
    auto messages = std::make_shared<MessageSink>();
    spdlog::default_logger()->sinks().push_back(messages);
    RecorderSink sink;
    const toml::table o{{"path", dir.string()}, {"raw", true}};
    if (!sink.configure(PluginConfig{o, "recorder", "", {}}).is_ok() || !sink.start().is_ok()) _exit(2);
    for (std::uint64_t i = 0; i < n; ++i) {
      sink.consume(imu_record(i));
      sink.consume(nav_record(i));
      if (i % 500 == 499) sink.flush();  // as the runtime does when the ring runs empty
    }
    sink.stop();
    std::uint64_t reports = 0, named = 0;
    for (const std::string& m : messages->messages) {
      if (m.find("cannot write") == std::string::npos) continue;
      ++reports;
      if (m.find(dir.string()) != std::string::npos) ++named;
    }
    char buf[128];
    const int len = std::snprintf(buf, sizeof buf, "%llu %llu %llu",
                                  static_cast<unsigned long long>(sink.dropped_rows()),
                                  static_cast<unsigned long long>(reports), static_cast<unsigned long long>(named));
    if (write(fds[1], buf, static_cast<std::size_t>(len)) != len) _exit(3);
    _exit(0);
  }
  close(fds[1]);
  char buf[128] = {};
  const ssize_t got = read(fds[0], buf, sizeof buf - 1);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ChildReport r;
  r.ran = WIFEXITED(status) && WEXITSTATUS(status) == 0 && got > 0;
  unsigned long long d = 0, rep = 0, named = 0;
  if (r.ran && std::sscanf(buf, "%llu %llu %llu", &d, &rep, &named) == 3) {
    r.dropped = d;
    r.reports = rep;
    r.named_reports = named;
  }
  return r;
}

TEST(RecorderDiskFull, KeepsWholeRowsReportsOnceAndCountsDrops) {
  TempDir dir;
  const rlim_t limit = 64 * 1024;
  const ChildReport r = record_under_limit(dir.path(), limit, 4000);
  ASSERT_TRUE(r.ran) << "the recorder crashed or failed to start under the size limit";
  // imu0 and nav0 outgrow the limit: each is reported exactly once, naming it.
  EXPECT_EQ(r.reports, 2u);
  EXPECT_EQ(r.named_reports, 2u);
  EXPECT_GT(r.dropped, 0u);
  for (const char* f : {"imu0/data.csv", "nav0/data.csv"}) {
    const auto p = dir.path() / f;
    const auto size = std::filesystem::file_size(p);
    EXPECT_LE(size, limit) << f;
    EXPECT_GT(size, limit / 2) << f << ": the rows that fitted were kept";
    expect_whole_csv(p);
  }
  expect_whole_csv(dir.path() / "diagnostics0/data.csv");
}

TEST(RecorderDiskFull, WithoutALimitNothingIsDropped) {
  TempDir dir;
  const ChildReport r = record_under_limit(dir.path(), RLIM_INFINITY, 4000);
  ASSERT_TRUE(r.ran);
  EXPECT_EQ(r.reports, 0u);
  EXPECT_EQ(r.dropped, 0u);
  expect_whole_csv(dir.path() / "imu0/data.csv");
  std::ifstream in(dir.path() / "imu0/data.csv");
  const auto lines = std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
  EXPECT_EQ(lines, 4001);  // header + every row
}

TEST(BufferedFile, FullDeviceFailsOnceThenDropsAndCounts) {
  BufferedFile f;
  ASSERT_TRUE(f.open("/dev/full"));
  f.row() += "a,b\n";
  f.commit();
  EXPECT_FALSE(f.flush());
  EXPECT_TRUE(f.failed());
  EXPECT_EQ(f.error(), ENOSPC);
  EXPECT_EQ(f.write_errors(), 1u);
  EXPECT_EQ(f.dropped_rows(), 1u);
  for (int i = 0; i < 3; ++i) {
    f.row() += "c,d\n";
    f.commit();
  }
  EXPECT_FALSE(f.flush());
  EXPECT_EQ(f.write_errors(), 1u);  // one failure, not one per flush
  EXPECT_EQ(f.dropped_rows(), 4u);
  EXPECT_TRUE(f.row().empty());
}

}  // namespace
}  // namespace insd::recorder
