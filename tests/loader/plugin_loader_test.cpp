#include "insd/loader/plugin_loader.hpp"

#include <dlfcn.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace fs = std::filesystem;
using insd::PluginKind;
using insd::loader::PluginLoader;

namespace {

const std::string kPluginDir = INSD_TEST_PLUGIN_DIR;

std::string plugin_file(const std::string& dir, const std::string& name) {
  return (fs::path{dir} / ("libinsd_" + name + ".so")).string();
}

// A private temporary folder, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "insd-loader-XXXXXX").string();
    path_ = mkdtemp(pattern.data()) != nullptr ? pattern : std::string{};
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

  // A copy of a test plugin under another file name.
  std::string copy_plugin(const std::string& from, const std::string& to) const {
    const std::string dest = plugin_file(path_, to);
    fs::copy_file(plugin_file(kPluginDir, from), dest, fs::copy_options::overwrite_existing);
    return dest;
  }

 private:
  std::string path_;
};

}  // namespace

TEST(PluginLoader, LoadsAPluginAndReadsItsDescriptor) {
  PluginLoader loader{{kPluginDir}};
  std::string error;
  const insd::PluginDescriptor* d = loader.load("test_source", PluginKind::kSource, error);
  ASSERT_NE(d, nullptr) << error;
  EXPECT_TRUE(error.empty());
  EXPECT_STREQ(d->name, "test_source");
  EXPECT_EQ(d->kind, PluginKind::kSource);
  EXPECT_EQ(d->abi_version, insd::kPluginAbiVersion);
  EXPECT_GT(d->options.size, 0u);
}

TEST(PluginLoader, CachesDescriptorsByName) {
  PluginLoader loader{{kPluginDir}};
  std::string error;
  const insd::PluginDescriptor* first = loader.load("test_sink", std::nullopt, error);
  const insd::PluginDescriptor* second = loader.load("test_sink", PluginKind::kSink, error);
  ASSERT_NE(first, nullptr) << error;
  EXPECT_EQ(first, second);
}

TEST(PluginLoader, InstantiatesAndDestroysThroughTheDescriptor) {
  PluginLoader loader{{kPluginDir}};
  std::string error;
  const insd::PluginDescriptor* d = loader.load("test_source", PluginKind::kSource, error);
  ASSERT_NE(d, nullptr) << error;
  // The plugin counts its live instances; reach the counter through the already-open library.
  void* handle = dlopen(plugin_file(kPluginDir, "test_source").c_str(), RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(handle, nullptr);
  const int* live = static_cast<const int*>(dlsym(handle, "insd_test_live_instances"));
  ASSERT_NE(live, nullptr);
  const int before = *live;
  {
    auto source = PluginLoader::instantiate<insd::Source>(*d);
    ASSERT_NE(source, nullptr);
    EXPECT_EQ(*live, before + 1);
    toml::table options{{"device", "/dev/null"}};
    EXPECT_TRUE(source->configure(insd::PluginConfig{options, "source[0]", "", {}}).is_ok());
  }
  EXPECT_EQ(*live, before);
  dlclose(handle);  // drops only the NOLOAD reference
}

TEST(PluginLoader, InstantiateRefusesTheWrongInterface) {
  PluginLoader loader{{kPluginDir}};
  std::string error;
  const insd::PluginDescriptor* d = loader.load("test_source", PluginKind::kSource, error);
  ASSERT_NE(d, nullptr) << error;
  EXPECT_EQ(PluginLoader::instantiate<insd::Sink>(*d), nullptr);
}

TEST(PluginLoader, MissingPluginListsEveryDirectorySearchedAndWhatWasThere) {
  TempDir empty;
  PluginLoader loader{{kPluginDir}};
  loader.set_config_path({empty.path(), "/nonexistent/insd-plugins"});
  std::string error;
  EXPECT_EQ(loader.load("test_sourse", std::nullopt, error), nullptr);
  EXPECT_NE(error.find("libinsd_test_sourse.so"), std::string::npos) << error;
  EXPECT_NE(error.find(kPluginDir), std::string::npos) << error;
  EXPECT_NE(error.find(empty.path() + ": no plugins"), std::string::npos) << error;
  EXPECT_NE(error.find("/nonexistent/insd-plugins: no such directory"), std::string::npos)
      << error;
  for (const char* found : {"test_source", "test_sink", "test_estimator", "abi_mismatch"}) {
    EXPECT_NE(error.find(found), std::string::npos) << found << " not listed in: " << error;
  }
  EXPECT_NE(error.find("did you mean 'test_source'?"), std::string::npos) << error;
}

TEST(PluginLoader, SearchPathIsBaseThenConfigDirectories) {
  PluginLoader loader{{"/a", "/b"}};
  loader.set_config_path({"/c", "/a"});
  const std::vector<std::string> expected{"/a", "/b", "/c"};  // duplicates searched once
  EXPECT_EQ(loader.search_path(), expected);
}

TEST(PluginLoader, DefaultSearchPathIsEnvironmentThenConfigThenNextToTheExecutable) {
  const char* saved = std::getenv("INSD_PLUGIN_PATH");
  const std::string restore = saved != nullptr ? saved : "";
  setenv("INSD_PLUGIN_PATH", "/env/one::/env/two", 1);
  PluginLoader loader;
  loader.set_config_path({"/from/config"});
  const std::vector<std::string> path = loader.search_path();
  if (saved != nullptr) setenv("INSD_PLUGIN_PATH", restore.c_str(), 1);
  else unsetenv("INSD_PLUGIN_PATH");

  ASSERT_EQ(path.size(), 4u);
  EXPECT_EQ(path[0], "/env/one");
  EXPECT_EQ(path[1], "/env/two");
  EXPECT_EQ(path[2], "/from/config");
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  EXPECT_EQ(path[3], (exe.parent_path().parent_path() / "lib/insd/plugins").string());
}

TEST(PluginLoader, EarlierDirectoryWins) {
  TempDir first;
  first.copy_plugin("test_sink", "test_sink");
  PluginLoader loader{{first.path(), kPluginDir}};
  const auto found = loader.discover();
  const auto sink = std::find_if(found.begin(), found.end(),
                                 [](const auto& f) { return f.name == "test_sink"; });
  ASSERT_NE(sink, found.end());
  EXPECT_EQ(sink->path, plugin_file(first.path(), "test_sink"));
  EXPECT_EQ(std::count_if(found.begin(), found.end(),
                          [](const auto& f) { return f.name == "test_sink"; }),
            1);
}

TEST(PluginLoader, KindMismatchIsRefusedNamingBothKinds) {
  PluginLoader loader{{kPluginDir}};
  std::string error;
  EXPECT_EQ(loader.load("test_source", PluginKind::kSink, error), nullptr);
  EXPECT_NE(error.find("is a source plugin, not a sink plugin"), std::string::npos) << error;
  EXPECT_NE(error.find(plugin_file(kPluginDir, "test_source")), std::string::npos) << error;
}

TEST(PluginLoader, AbiMismatchIsRefusedWithoutCallingThePlugin) {
  // The plugin's descriptor function aborts: reaching the assertions proves it was not called.
  PluginLoader loader{{kPluginDir}};
  std::string error;
  EXPECT_EQ(loader.load("abi_mismatch", std::nullopt, error), nullptr);
  EXPECT_NE(error.find("ABI version 999"), std::string::npos) << error;
  EXPECT_NE(error.find("ABI version " + std::to_string(insd::kPluginAbiVersion)),
            std::string::npos)
      << error;
  EXPECT_NE(error.find(plugin_file(kPluginDir, "abi_mismatch")), std::string::npos) << error;
}

TEST(PluginLoader, WorldWritableFileIsRefusedWithTheFix) {
  TempDir dir;
  const std::string path = dir.copy_plugin("test_source", "test_source");
  ASSERT_EQ(chmod(path.c_str(), 0666), 0);
  PluginLoader loader{{dir.path()}};
  std::string error;
  EXPECT_EQ(loader.load("test_source", std::nullopt, error), nullptr);
  EXPECT_NE(error.find("world-writable"), std::string::npos) << error;
  EXPECT_NE(error.find("chmod o-w " + path), std::string::npos) << error;
}

TEST(PluginLoader, FileOwnedByAnotherUserIsRefusedWithTheFix) {
  if (geteuid() != 0) GTEST_SKIP() << "chown to another user needs root";
  const passwd* nobody = getpwnam("nobody");
  if (nobody == nullptr) GTEST_SKIP() << "no user 'nobody'";
  TempDir dir;
  const std::string path = dir.copy_plugin("test_source", "test_source");
  ASSERT_EQ(chown(path.c_str(), nobody->pw_uid, nobody->pw_gid), 0);
  PluginLoader loader{{dir.path()}};
  std::string error;
  EXPECT_EQ(loader.load("test_source", std::nullopt, error), nullptr);
  EXPECT_NE(error.find("owned by nobody"), std::string::npos) << error;
  EXPECT_NE(error.find("neither root nor the user running insd"), std::string::npos) << error;
  EXPECT_NE(error.find("chown root " + path), std::string::npos) << error;
}

TEST(PluginLoader, FileNamedForAnotherPluginIsRefused) {
  TempDir dir;
  dir.copy_plugin("test_source", "renamed");
  PluginLoader loader{{dir.path()}};
  std::string error;
  EXPECT_EQ(loader.load("renamed", std::nullopt, error), nullptr);
  EXPECT_NE(error.find("calls itself 'test_source'"), std::string::npos) << error;
}

TEST(PluginLoader, NameThatWouldLeaveTheDirectoryIsRefused) {
  PluginLoader loader{{kPluginDir}};
  std::string error;
  EXPECT_EQ(loader.load("../loader/test_source", std::nullopt, error), nullptr);
  EXPECT_NE(error.find("invalid plugin name"), std::string::npos) << error;
}

TEST(PluginLoader, DiscoverListsGoodPluginsAndReportsBrokenOnes) {
  PluginLoader loader{{kPluginDir}};
  const auto found = loader.discover();
  auto find = [&](const std::string& name) {
    return std::find_if(found.begin(), found.end(), [&](const auto& f) { return f.name == name; });
  };
  const auto source = find("test_source");
  ASSERT_NE(source, found.end());
  EXPECT_TRUE(source->error.empty()) << source->error;
  EXPECT_EQ(source->kind, PluginKind::kSource);
  EXPECT_EQ(source->version, "0.1");
  EXPECT_EQ(source->description, "test source for the loader");
  EXPECT_EQ(source->path, plugin_file(kPluginDir, "test_source"));

  const auto estimator = find("test_estimator");
  ASSERT_NE(estimator, found.end());
  EXPECT_EQ(estimator->kind, PluginKind::kEstimator);

  const auto broken = find("abi_mismatch");
  ASSERT_NE(broken, found.end());
  EXPECT_NE(broken->error.find("ABI version 999"), std::string::npos) << broken->error;
}
