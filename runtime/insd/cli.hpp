// Command line of `insd`: parsing only, so it can be tested and documented in one place.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace insd::cli {

// Exit codes (documented in --help and the README).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;  // a required plugin failed while running
inline constexpr int kExitUsage = 2;         // bad command line
inline constexpr int kExitBadConfig = 3;     // the config file is invalid (nothing was started)
inline constexpr int kExitStartFailed = 4;   // a plugin there but refused, or that could not be configured
inline constexpr int kExitSystemUnfit = 5;   // --check-system: this machine cannot run the set-up

enum class Action { kRun, kCheckConfig, kCheckSystem, kListPlugins, kDescribe, kVersion, kHelp };

struct Options {
  Action action = Action::kHelp;
  std::string config_path;
  std::string describe_name;
  double duration_s = 0.0;  // 0 = until a signal or the end of the data
  bool allow_unsafe_config = false;  // development: accept a group/world-writable config file
};

// Returns the options, or std::nullopt with `error` set.
std::optional<Options> parse(const std::vector<std::string>& args, std::string& error);
const char* usage();

}  // namespace insd::cli
