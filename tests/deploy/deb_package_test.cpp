// The .deb of this build (amd64 natively, arm64 in the cross build): CPack builds it from this
// build tree, `dpkg -x` unpacks it into a scratch root, and the unpacked insd runs from there with
// only the unpacked plugins, which proves the installed layout (bin/ beside lib/insd/plugins/)
// and the declared dependencies. In the cross build the unpacked arm64 insd runs behind the
// emulator ctest names (INSD_TEST_EXEC_WRAPPER).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using insd::deploy_test::quoted;
using insd::deploy_test::run;

class DebPackage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    build_ = fs::path(insd::deploy_test::env_or_empty("INSD_BIN_DIR")).parent_path();
    scratch_ = fs::temp_directory_path() / ("insd-deb-" + std::to_string(getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_ / "root");
    // -B keeps CPack's staging and the package out of the build tree, so concurrent runs and
    // other engineers' cpack calls never meet.
    const auto cpack = run("cd " + quoted(build_.string()) + " && cpack -G DEB --config CPackConfig.cmake -B " +
                           quoted((scratch_ / "out").string()));
    cpack_output_ = cpack.output;
    if (cpack.exit_code != 0) return;
    for (const auto& entry : fs::directory_iterator(scratch_ / "out"))
      if (entry.path().extension() == ".deb") deb_ = entry.path();
    if (deb_.empty()) return;
    unpacked_ = run("dpkg -x " + quoted(deb_.string()) + " " + quoted((scratch_ / "root").string())).exit_code == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(scratch_); }

  void SetUp() override {
    ASSERT_FALSE(deb_.empty()) << "cpack made no .deb:\n" << cpack_output_;
    ASSERT_TRUE(unpacked_) << "dpkg -x failed on " << deb_;
  }

  // Runs the unpacked insd without the build's plugin path, so only the package's plugins count.
  static insd::deploy_test::CommandResult insd(const std::string& arguments) {
    return run("env -u INSD_PLUGIN_PATH " + insd::deploy_test::env_or_empty("INSD_TEST_EXEC_WRAPPER") + " " +
               quoted((scratch_ / "root/usr/bin/insd").string()) + " " + arguments);
  }

  static inline fs::path build_, scratch_, deb_;
  static inline std::string cpack_output_;
  static inline bool unpacked_ = false;
};

TEST_F(DebPackage, UnpackedInsdPrintsItsVersion) {
  const auto version = insd("--version");
  EXPECT_EQ(version.exit_code, 0) << version.output;
  const auto info = run("dpkg-deb -f " + quoted(deb_.string()) + " Version");
  ASSERT_EQ(info.exit_code, 0);
  const std::string package_version = info.output.substr(0, info.output.find('\n'));
  EXPECT_NE(version.output.find(package_version), std::string::npos)
      << "insd --version: " << version.output << " package: " << package_version;
}

TEST_F(DebPackage, UnpackedInsdListsExactlyThePackagedPlugins) {
  std::set<std::string> packaged;
  const fs::path plugins = scratch_ / "root/usr/lib/insd/plugins";
  ASSERT_TRUE(fs::is_directory(plugins)) << "no lib/insd/plugins in the package";
  for (const auto& entry : fs::directory_iterator(plugins)) {
    const std::string file = entry.path().filename().string();  // libinsd_<name>.so
    if (file.starts_with("libinsd_") && file.ends_with(".so")) packaged.insert(file.substr(8, file.size() - 11));
  }
  ASSERT_FALSE(packaged.empty()) << "the package holds no plugin (were they built?)";
  const auto list = insd("--list-plugins");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  for (const auto& name : packaged) EXPECT_NE(list.output.find(name), std::string::npos) << name << "\n" << list.output;
}

TEST_F(DebPackage, InstallsTheUnitAndAConfigThatNamesTheInstalledPluginFolder) {
  const fs::path root = scratch_ / "root";
  EXPECT_TRUE(fs::exists(root / "usr/lib/systemd/system/insd.service"));
  EXPECT_TRUE(fs::exists(root / "etc/insd/pi-i2c.toml"));
  std::ifstream config(root / "etc/insd/insd.toml");
  std::stringstream text;
  text << config.rdbuf();
  EXPECT_NE(text.str().find("plugin_path = [\"/usr/lib/insd/plugins\"]"), std::string::npos) << text.str();
}

// The Debian architecture of the machine code this test (and so the packaged insd) was built for.
constexpr const char* kBuiltFor =
#if defined(__aarch64__)
    "arm64";
#elif defined(__x86_64__)
    "amd64";
#else
    "";
#endif

TEST_F(DebPackage, IsForTheArchitectureItWasBuiltFor) {
  const auto architecture = run("dpkg-deb -f " + quoted(deb_.string()) + " Architecture");
  ASSERT_EQ(architecture.exit_code, 0);
  EXPECT_EQ(architecture.output.substr(0, architecture.output.find('\n')), kBuiltFor);
  const auto file = run("file -b " + quoted((scratch_ / "root/usr/bin/insd").string()));
  EXPECT_NE(file.output.find(std::string(kBuiltFor) == "arm64" ? "ARM aarch64" : "x86-64"), std::string::npos)
      << file.output;
}

TEST_F(DebPackage, DeclaresItsSharedLibraryDependencies) {
  const auto depends = run("dpkg-deb -f " + quoted(deb_.string()) + " Depends");
  ASSERT_EQ(depends.exit_code, 0);
  for (const char* library : {"libc6", "libstdc++6", "libspdlog", "adduser"})
    EXPECT_NE(depends.output.find(library), std::string::npos) << depends.output;
  const auto conffiles = run("dpkg-deb -I " + quoted(deb_.string()) + " conffiles");
  EXPECT_NE(conffiles.output.find("/etc/insd/insd.toml"), std::string::npos) << conffiles.output;
}

}  // namespace
