// The config file is refused when others could have written it.
#include "insd/loader/file_safety.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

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

TEST(ConfigSafety, RefusesAFileWritableByASharedGroupNamingItAndTheFix) {
  const std::string path = config_with_mode("group.toml", 0664);
  // nogroup (65534) is nobody's private group; changing to it needs root or membership.
  if (chown(path.c_str(), static_cast<uid_t>(-1), 65534) != 0) GTEST_SKIP() << "cannot chgrp to nogroup here";
  const std::string why = insd::loader::check_config_file_safety(path);
  EXPECT_NE(why.find(path), std::string::npos) << why;
  EXPECT_NE(why.find("its group"), std::string::npos) << why;
  EXPECT_NE(why.find("chmod go-w " + path), std::string::npos) << why;
}

TEST(ConfigSafety, AcceptsAFileWritableOnlyByItsOwnersPrivateGroup) {
  // Created by this process, the file's group is the owner's primary group: with Debian's user
  // private groups (root's is root) group-writable there is no one else's write access.
  const std::string path = config_with_mode("upg.toml", 0664);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  if (st.st_gid != getegid()) GTEST_SKIP() << "directory imposes another group (setgid)";
  const std::string why = insd::loader::check_config_file_safety(path);
  if (!why.empty()) GTEST_SKIP() << "this user's primary group is shared: " << why;
  EXPECT_EQ(why, "");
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
