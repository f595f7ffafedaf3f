// The sim's declared options are usable as declared, and the built plugin exports them.
#include <dlfcn.h>

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/plugin.hpp"
#include "insd/sim/sim_options.hpp"

namespace insd::sim {
namespace {

void check_defaults(const OptionSpec* specs, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const OptionSpec& s = specs[i];
    SCOPED_TRACE(s.key);
    ASSERT_NE(std::string(s.meaning), "");
    if (s.children != nullptr) check_defaults(s.children, s.n_children);
    if (s.default_toml == nullptr || s.default_toml[0] == '\0') continue;
    toml::table t;
    ASSERT_NO_THROW(t = toml::parse(std::string("v = ") + s.default_toml));
    const toml::node& v = *t.get("v");
    auto in_range = [&](const toml::node& x) {
      if (!x.is_number()) return true;
      const double d = x.is_integer() ? static_cast<double>(x.as_integer()->get())
                                      : x.as_floating_point()->get();
      return d >= s.min && d <= s.max;
    };
    if (s.type == OptionType::kFloat || s.type == OptionType::kInteger ||
        s.type == OptionType::kNumberOrKeyword) {
      EXPECT_TRUE(in_range(v)) << "default out of its own range";
    }
    if (s.type == OptionType::kFloatArray) {
      ASSERT_TRUE(v.is_array());
      EXPECT_EQ(static_cast<int>(v.as_array()->size()), s.length);
      for (const toml::node& x : *v.as_array()) EXPECT_TRUE(in_range(x));
    }
  }
}

TEST(SimOptions, EveryDeclaredDefaultParsesAndIsInItsRange) {
  check_defaults(kSimOptions, std::size(kSimOptions));
}

TEST(SimPlugin, BuiltLibraryExportsTheSimSourceDescriptor) {
  const char* dir = std::getenv("INSD_PLUGIN_PATH");
  if (dir == nullptr) GTEST_SKIP() << "INSD_PLUGIN_PATH not set (run through ctest)";
  const std::string path = std::string(dir) + "/libinsd_sim.so";
  void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(lib, nullptr) << dlerror();
  const auto* abi = static_cast<const std::uint32_t*>(dlsym(lib, INSD_PLUGIN_ABI_SYMBOL));
  ASSERT_NE(abi, nullptr);
  EXPECT_EQ(*abi, kPluginAbiVersion);
  using DescriptorFn = const PluginDescriptor* (*)();
  auto fn = reinterpret_cast<DescriptorFn>(dlsym(lib, INSD_PLUGIN_DESCRIPTOR_SYMBOL));
  ASSERT_NE(fn, nullptr);
  const PluginDescriptor* d = fn();
  EXPECT_EQ(std::string(d->name), "sim");
  EXPECT_EQ(d->kind, PluginKind::kSource);
  EXPECT_EQ(d->options.size, std::size(kSimOptions));
  void* source = d->create();
  ASSERT_NE(source, nullptr);
  d->destroy(source);
  dlclose(lib);
}

}  // namespace
}  // namespace insd::sim
