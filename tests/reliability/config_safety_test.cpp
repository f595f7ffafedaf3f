// The config file is refused when others could have written it.
#include "insd/loader/file_safety.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>

namespace {

std::string config_with_mode(const std::string& name, mode_t mode) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << "[[source]]\nplugin = \"sim\"\n";
  chmod(path.c_str(), mode);
  return path;
}

}  // namespace

TEST(ConfigSafety, AcceptsAFileOnlyItsOwnerMayWrite) {
  EXPECT_EQ(insd::loader::check_config_file_safety(config_with_mode("ok.toml", 0644)), "");
  EXPECT_EQ(insd::loader::check_config_file_safety(config_with_mode("ro.toml", 0400)), "");
}

TEST(ConfigSafety, RefusesAGroupWritableFileNamingItAndTheFix) {
  const std::string path = config_with_mode("group.toml", 0664);
  const std::string why = insd::loader::check_config_file_safety(path);
  EXPECT_NE(why.find(path), std::string::npos) << why;
  EXPECT_NE(why.find("its group"), std::string::npos) << why;
  EXPECT_NE(why.find("chmod go-w " + path), std::string::npos) << why;
}

TEST(ConfigSafety, RefusesAWorldWritableFile) {
  const std::string why = insd::loader::check_config_file_safety(config_with_mode("world.toml", 0606));
  EXPECT_NE(why.find("every user"), std::string::npos) << why;
}

TEST(ConfigSafety, LeavesAMissingFileToTheConfigReader) {
  EXPECT_EQ(insd::loader::check_config_file_safety(::testing::TempDir() + "/no_such.toml"), "");
}

TEST(ConfigSafety, TheEnvironmentOverrideIsExplicit) {
  unsetenv("INSD_ALLOW_UNSAFE_CONFIG");
  EXPECT_FALSE(insd::loader::unsafe_config_allowed_by_env());
  setenv("INSD_ALLOW_UNSAFE_CONFIG", "yes", 1);
  EXPECT_FALSE(insd::loader::unsafe_config_allowed_by_env());  // only "1" counts
  setenv("INSD_ALLOW_UNSAFE_CONFIG", "1", 1);
  EXPECT_TRUE(insd::loader::unsafe_config_allowed_by_env());
  unsetenv("INSD_ALLOW_UNSAFE_CONFIG");
}
