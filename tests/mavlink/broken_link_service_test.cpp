// The service itself with its MAVLink links broken under it, in real time: insd flies the
// simulated robot at 100 Hz for 5 s with two mavlink sinks, one on a serial device (a pty) that
// vanishes 1.5 s in and comes back 1.5 s later on a new port (another program's pty taking the
// freed number in between), one to a UDP port nobody listens on.
// The estimator keeps its deadlines (the links cost their sink threads only), the serial outage is
// reported once and the link retried until it is back (frames arriving again, decoded by
// node-mavlink), and a UDP port without a listener is no outage at all.
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../dds/dds_test_support.hpp"
#include "node_decoder.hpp"
#include "pty.hpp"

namespace insd::mavlink_test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string bin(const std::string& name) { return dds::test::env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/" + name; }

// A UDP port on the loopback that was bound and closed again: nobody listens there.
std::uint16_t closed_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

int count_containing(const std::vector<std::string>& lines, const std::string& a, const std::string& b = "") {
  int n = 0;
  for (const auto& l : lines)
    if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) ++n;
  return n;
}

// cycles and misses of the recorder's last diagnostics row.
std::pair<long, long> last_deadline_counts(const fs::path& recording) {
  std::ifstream in(recording / "diagnostics0" / "data.csv");
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') last = line;
  std::istringstream row(last);
  std::string t, cycles, misses;
  std::getline(row, t, ',');
  std::getline(row, cycles, ',');
  std::getline(row, misses, ',');
  return {cycles.empty() ? -1 : std::stol(cycles), misses.empty() ? -1 : std::stol(misses)};
}

TEST(MavlinkService, DeadlinesKeptWhileTheLinksAreBrokenAndTheOutageReportedOnceAndRetried) {
  const fs::path dir = fs::temp_directory_path() / ("insd_mavlink_svc_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path device = dir / "ttyTELEM2";
  auto pty = std::make_unique<Pty>();
  fs::create_symlink(pty->slave, device);
  const std::uint16_t dead_port = closed_udp_port();
  const fs::path config = dir / "insd.toml";
  {
    std::ofstream cfg(config);
    cfg << "[runtime]\nrate_hz = 100\npriority = 1\nlock_memory = false\n\n"
        << "[[source]]\nplugin = \"sim\"\nspeed = 1.0\nrandom_seed = 1\n\n"
        << "[estimator]\nprimary = \"complementary\"\n\n"
        << "[[sink]]\nplugin = \"mavlink\"\ntransport = \"serial\"\ndevice = \"" << device.string()
        << "\"\nbaud = 115200\nrate_hz = 30.0\ngps_input = true\nretry_min_s = 0.2\nretry_max_s = 0.4\n\n"
        << "[[sink]]\nplugin = \"mavlink\"\nhost = \"127.0.0.1\"\nport = " << dead_port << "\n\n"
        << "[[sink]]\nplugin = \"recorder\"\npath = \"" << (dir / "rec").string() << "\"\nraw = false\n";
  }
  auto insd = dds::test::spawn_process({bin("insd"), "--config", config.string(), "--duration", "5"}, true);
  std::vector<std::uint8_t> before, after;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < 1500ms) {  // the flight controller reads along
    pty->drain_into(before);
    std::this_thread::sleep_for(20ms);
  }
  pty->drain_into(before);
  // Unplugged: the pty's slave side is gone, writes fail, and the device node goes with it, as
  // udev removes a USB adapter's. The name must not dangle into /dev/pts: the kernel reuses a freed
  // pty number, and a test running beside this one that opens a pty in the gap would get it, so
  // insd's retry would open that test's port (seen in CI: "up again" 1 s before the plug-in).
  // The neighbour here opens one in the gap on purpose, once insd has closed its end (the number
  // is free only then): it gets the freed number and must hear nothing.
  const std::string unplugged = pty->slave;
  pty.reset();
  fs::remove(device);
  std::this_thread::sleep_for(300ms);
  const Pty neighbour;
  std::printf("unplugged %s; the neighbour's pty is %s\n", unplugged.c_str(), neighbour.slave.c_str());
  std::this_thread::sleep_for(1200ms);
  auto back = std::make_unique<Pty>();  // plugged back in, as a new port behind the same name
  fs::create_symlink(back->slave, device);
  while (!insd->poll()) {
    back->drain_into(after);
    std::this_thread::sleep_for(20ms);
  }
  back->drain_into(after);
  EXPECT_TRUE(neighbour.drain().empty()) << "insd wrote to a port that is not behind its device name";
  ASSERT_TRUE(insd->succeeded()) << "insd did not run its 5 s cleanly";
  std::vector<std::string> said = insd->lines();
  for (const auto& l : insd->error_lines()) said.push_back(l);
  for (const auto& l : said)
    if (l.find("mavlink") != std::string::npos) std::printf("insd: %s\n", l.c_str());

  // Deadlines: 5 s of a 100 Hz cycle; 5 % leaves room for a loaded, unprivileged CI machine.
  const auto [cycles, misses] = last_deadline_counts(dir / "rec");
  EXPECT_GT(cycles, 350) << "the recorder's diagnostics give " << cycles << " cycles";
  EXPECT_GE(misses, 0);
  EXPECT_LE(misses * 20, cycles) << misses << " deadline misses in " << cycles << " cycles with the links broken";
  std::printf("broken links: %ld deadline misses in %ld cycles\n", misses, cycles);

  // The serial outage: reported once (not per frame, not per retry), the link reopened after it.
  const std::string serial = "serial " + device.string();
  EXPECT_EQ(count_containing(said, serial, "retrying after"), 1) << "the outage must be reported exactly once";
  EXPECT_EQ(count_containing(said, serial, "up again"), 1) << "the link was not reopened";
  EXPECT_EQ(count_containing(said, " 1 outage(s)"), 1) << "the serial sink's summary";
  const DecodeResult first = decode_with_node(before);
  const DecodeResult again = decode_with_node(after);
  EXPECT_EQ(first.summary.number("crc_errors"), 0);
  EXPECT_EQ(again.summary.number("crc_errors"), 0);
  EXPECT_GE(first.named("ODOMETRY").size(), 20u) << "1.5 s at 30 Hz before the unplugging";
  EXPECT_GE(again.named("ODOMETRY").size(), 20u) << "frames after the link came back";
  EXPECT_GE(again.named("GPS_INPUT").size(), 1u);

  // UDP to a port without a listener: the frames go nowhere, which is no outage (insd cannot tell,
  // and a flight controller or router may start listening at any time).
  const std::string udp = "udp 127.0.0.1:" + std::to_string(dead_port);
  EXPECT_EQ(count_containing(said, udp, "retrying after"), 0) << "a UDP port without a listener is not a broken link";
  EXPECT_EQ(count_containing(said, " 0 outage(s)"), 1) << "the UDP sink's summary";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace insd::mavlink_test
