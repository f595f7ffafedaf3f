// The built plugins as the runtime sees them: loaded with dlopen, described by their descriptor,
// configured from TOML and run against a fake SourceContext.
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>

#include "../imu_i2c/fake_source_context.hpp"
#include "../support/built_plugin.hpp"
#include "insd/imu_io/socketcan.hpp"
#include "insd/imu_io/linux_i2c.hpp"
#include "insd/plugin.hpp"
#include "mbed_traffic.hpp"

namespace insd::test {
namespace {

std::set<std::string> keys(const OptionTable& t) {
  std::set<std::string> k;
  for (std::size_t i = 0; i < t.size; ++i) k.insert(t.specs[i].key);
  return k;
}

TEST(ImuPlugins, DescribeThemselvesAsSources) {
  for (const char* name : {"imu_i2c", "imu_can"}) {
    BuiltPlugin p(name);
    ASSERT_NE(p.descriptor, nullptr) << name;
    EXPECT_EQ(p.descriptor->kind, PluginKind::kSource);
    EXPECT_STREQ(p.descriptor->name, name);
    EXPECT_GT(p.descriptor->options.size, 3u);
    for (std::size_t i = 0; i < p.descriptor->options.size; ++i)
      EXPECT_STRNE(p.descriptor->options.specs[i].meaning, "") << name << " " << p.descriptor->options.specs[i].key;
  }
  EXPECT_TRUE(keys(BuiltPlugin("imu_i2c").descriptor->options).count("devices"));
  EXPECT_TRUE(keys(BuiltPlugin("imu_can").descriptor->options).count("interface"));
}

TEST(ImuPlugins, CanPluginReplaysACandumpLogRelativeToItsConfig) {
  char tmpl[] = "/tmp/insd_imu_can_plugin_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  {
    std::ofstream log(dir + "/drive.log");
    for (std::uint16_t n = 0; n < 10; ++n)
      for (const auto& f : frames_of(mbed_sample(n, n * 5000u))) {
        char line[80];
        std::snprintf(line, sizeof line, "(1700000000.%06u) can0 %03X#", 1000u + n * 5000u, f.can_id);
        log << line;
        for (int i = 0; i < 8; ++i) {
          std::snprintf(line, sizeof line, "%02X", f.data[i]);
          log << line;
        }
        log << "\n";
      }
  }
  BuiltPlugin p("imu_can");
  ASSERT_NE(p.descriptor, nullptr);
  auto source = p.create<Source>();
  const toml::table options = toml::parse(R"(transport = "candump"
log_file = "drive.log"
replay_speed = "max"
stats_interval_s = 0.0)");
  const std::string config_path = dir + "/robot.toml";
  PluginConfig config{.options = options, .instance_name = "source[0] mbed", .config_path = config_path, .site = {}};
  ASSERT_TRUE(source->configure(config));
  EXPECT_TRUE(source->as_fast_as_possible());
  FakeSourceContext ctx(0, true);
  const Status s = source->run(ctx);
  EXPECT_TRUE(s) << s.message();
  EXPECT_EQ(ctx.imu.size(), 10u);
  std::remove((dir + "/drive.log").c_str());
  rmdir(dir.c_str());
}

TEST(ImuPlugins, I2cPluginNamesTheBusItCannotOpen) {
  BuiltPlugin p("imu_i2c");
  ASSERT_NE(p.descriptor, nullptr);
  auto source = p.create<Source>();
  const toml::table options = toml::parse(R"(bus = "/dev/i2c-insd-absent"
devices = [{chip = "mpu9250", address = 0x68}])");
  PluginConfig config{.options = options, .instance_name = "source[0] imu", .config_path = "", .site = {}};
  ASSERT_TRUE(source->configure(config));
  FakeSourceContext ctx;
  const Status s = source->run(ctx);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("/dev/i2c-insd-absent"), std::string::npos) << s.message();
  EXPECT_TRUE(ctx.records.empty());
}

TEST(ImuPlugins, I2cPluginRejectsABadDeviceListAtConfigure) {
  BuiltPlugin p("imu_i2c");
  ASSERT_NE(p.descriptor, nullptr);
  auto source = p.create<Source>();
  const toml::table options = toml::parse(R"(devices = [{chip = "itg3200", address = 0x68}])");
  PluginConfig config{.options = options, .instance_name = "source[0] imu", .config_path = "", .site = {}};
  const Status s = source->configure(config);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("accelerometer"), std::string::npos) << s.message();
}

TEST(SocketCan, OpenFailsWithAReasonWhenThereIsNoSuchInterface) {
  imu_io::SocketCanSource source("insdnone0", 100);
  EXPECT_FALSE(source.open());
  EXPECT_FALSE(source.error().empty());
}

TEST(LinuxI2c, OpenFailsNamingTheDevice) {
  imu_io::LinuxI2cTransport bus;
  std::string error;
  EXPECT_FALSE(bus.open("/dev/i2c-insd-absent", imu_io::I2cMode::kSmbus, error));
  EXPECT_NE(error.find("/dev/i2c-insd-absent"), std::string::npos) << error;
  std::uint8_t b = 0;
  EXPECT_EQ(bus.read_byte(0x68, 0x75, b), imu_io::I2cError::kIo) << "a closed bus fails, it does not crash";
}

}  // namespace
}  // namespace insd::test
