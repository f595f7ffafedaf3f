// A plugin library of this build loaded the way the runtime loads it: dlopen from
// INSD_PLUGIN_PATH (ctest sets it), its ABI version checked, its descriptor fetched. Each step
// that fails is a test failure; `descriptor` stays null then.
#pragma once

#include <dlfcn.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "insd/plugin.hpp"

namespace insd::test {

struct BuiltPlugin {
  void* handle = nullptr;
  const PluginDescriptor* descriptor = nullptr;

  explicit BuiltPlugin(const std::string& name) {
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
  ~BuiltPlugin() {
    if (handle) dlclose(handle);
  }
  BuiltPlugin(const BuiltPlugin&) = delete;
  BuiltPlugin& operator=(const BuiltPlugin&) = delete;

  // An instance of the plugin's class (a Source, Sink or Estimator as its kind says).
  template <class Interface>
  std::unique_ptr<Interface, void (*)(void*)> create() const {
    return {static_cast<Interface*>(descriptor->create()), descriptor->destroy};
  }
};

}  // namespace insd::test
