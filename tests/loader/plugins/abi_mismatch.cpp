// A plugin built "for another ABI": the loader must refuse it from the data symbol alone. Its
// descriptor function aborts, so a loader that called it would kill the test.
#include <cstdint>
#include <cstdlib>

#include "insd/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const std::uint32_t insd_plugin_abi_version = 999;

extern "C" __attribute__((visibility("default"))) const insd::PluginDescriptor*
insd_plugin_descriptor() {
  std::abort();
}
