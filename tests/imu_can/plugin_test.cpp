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
#include "insd/imu_io/socketcan.hpp"
#include "insd/imu_io/linux_i2c.hpp"
#include "insd/plugin.hpp"
#include "mbed_traffic.hpp"

namespace insd::test {
namespace {

struct LoadedPlugin {
  void* handle = nullptr;
  const PluginDescriptor* descriptor = nullptr;
  explicit LoadedPlugin(const std::string& name) {
    const char* dir = std::getenv("INSD_PLUGIN_PATH");
    const std::string path = std::string(dir ? dir : ".") + "/libinsd_" + name + ".so";
    handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    EXPECT_NE(handle, nullptr) << dlerror();
    if (!handle) return;
    const auto* abi = static_cast<const std::uint32_t*>(dlsym(handle, INSD_PLUGIN_ABI_SYMBOL));
    EXPECT_NE(abi, nullptr);
    if (abi) {
      EXPECT_EQ(*abi, kPluginAbiVersion);
    }
    auto fn = reinterpret_cast<const PluginDescriptor* (*)()>(dlsym(handle, INSD_PLUGIN_DESCRIPTOR_SYMBOL));
    EXPECT_NE(fn, nullptr);
    if (fn) descriptor = fn();
  }
  ~LoadedPlugin() {
    if (handle) dlclose(handle);
  }
  std::unique_ptr<Source, void (*)(void*)> create() const {
    return {static_cast<Source*>(descriptor->create()), descriptor->destroy};
  }
};

std::set<std::string> keys(const OptionTable& t) {
  std::set<std::string> k;
  for (std::size_t i = 0; i < t.size; ++i) k.insert(t.specs[i].key);
  return k;
}

TEST(ImuPlugins, DescribeThemselvesAsSources) {
  for (const char* name : {"imu_i2c", "imu_can"}) {
    LoadedPlugin p(name);
    ASSERT_NE(p.descriptor, nullptr) << name;
    EXPECT_EQ(p.descriptor->kind, PluginKind::kSource);
    EXPECT_STREQ(p.descriptor->name, name);
    EXPECT_GT(p.descriptor->options.size, 3u);
    for (std::size_t i = 0; i < p.descriptor->options.size; ++i)
      EXPECT_STRNE(p.descriptor->options.specs[i].meaning, "") << name << " " << p.descriptor->options.specs[i].key;
  }
  EXPECT_TRUE(keys(LoadedPlugin("imu_i2c").descriptor->options).count("devices"));
  EXPECT_TRUE(keys(LoadedPlugin("imu_can").descriptor->options).count("interface"));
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
  LoadedPlugin p("imu_can");
  ASSERT_NE(p.descriptor, nullptr);
  auto source = p.create();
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
  LoadedPlugin p("imu_i2c");
  ASSERT_NE(p.descriptor, nullptr);
  auto source = p.create();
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
  LoadedPlugin p("imu_i2c");
  ASSERT_NE(p.descriptor, nullptr);
  auto source = p.create();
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
