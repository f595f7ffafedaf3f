// libFuzzer entry for the service configuration, the way `insd --check-config` reads it: the TOML
// text is parsed and every section validated, the plugin tables against the options of plugins
// loaded from a folder of stand-ins (stub_plugin.cpp: the real plugins' option tables, nested
// tables and arrays of tables included). Then the same text is validated directly against a
// table with every option type (fuzz_options.hpp). An accepted config's imu_i2c / imu_can tables
// go on to those plugins' option translators. Any crash, sanitizer report, or a config accepted
// with issues, is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "fuzz_options.hpp"
#include "insd/config/issue.hpp"
#include "insd/config/service_config.hpp"
#include "insd/config/validate.hpp"
#include "insd/imu_io/can_config.hpp"
#include "insd/imu_io/i2c_config.hpp"
#include "insd/loader/plugin_loader.hpp"

namespace {

insd::loader::PluginLoader* g_loader = nullptr;

bool g_verbose = false;

void check_issues(const std::vector<insd::config::Issue>& issues) {
  for (const auto& i : issues) {
    if (i.line < 0 || i.column < 0 || i.message.empty()) std::abort();
  }
  const std::string text = insd::config::format_issues(issues);
  if (g_verbose) std::fprintf(stderr, "%s--\n", text.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // One loader for the whole run, as in insd: descriptors stay cached between inputs.
  g_loader = new insd::loader::PluginLoader(std::vector<std::string>{INSD_FUZZ_PLUGIN_DIR});
  // INSD_FUZZ_VERBOSE=1: print what the validator said of each input (to read a corpus file).
  g_verbose = std::getenv("INSD_FUZZ_VERBOSE") != nullptr;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (g_loader == nullptr) LLVMFuzzerInitialize(nullptr, nullptr);
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  const insd::config::LoadResult r = insd::config::parse_service_config(text, "fuzz.toml", *g_loader);
  if (r.config.has_value() != r.issues.empty()) std::abort();
  check_issues(r.issues);
  if (r.config) {
    // What the sensor plugins' configure() does next with their validated tables (the
    // translators live in libs/imu_io, so they are fuzzed here with the tables they really get).
    for (const auto& src : r.config->sources) {
      if (src.plugin == "imu_i2c") {
        insd::imu_io::I2cSourceConfig c;
        (void)insd::imu_io::parse_i2c_source_config(src.options, c);
      } else if (src.plugin == "imu_can") {
        insd::imu_io::CanSourceConfig c;
        (void)insd::imu_io::parse_can_source_config(src.options, c);
      }
    }
  }

  toml::table root;
  try {
    root = toml::parse(text, std::string_view{"fuzz.toml"});
  } catch (const toml::parse_error&) {
    return 0;
  }
  std::vector<insd::config::Issue> issues;
  (void)insd::config::validate(root, insd::options_of(insd::fuzz::kEveryOption), "fuzz.toml", "",
                               issues);
  (void)insd::config::validate_known(root, insd::options_of(insd::fuzz::kEveryOption),
                                     "fuzz.toml", "[x]", issues);
  // Every sub-table too, so nested input reaches the validator without the right key names.
  for (auto&& [key, node] : root) {
    if (const toml::table* t = node.as_table()) {
      (void)insd::config::validate(*t, insd::options_of(insd::fuzz::kEveryOption), "fuzz.toml",
                                   insd::config::nested_where("", key.str()), issues);
    }
  }
  check_issues(issues);
  return 0;
}
