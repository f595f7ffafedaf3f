#include "cli.hpp"

#include <charconv>
#include <cmath>

namespace insd::cli {

const char* usage() {
  return R"(usage: insd [options]
  --config FILE          run the service described by FILE (TOML)
  --check-config FILE    validate FILE and every plugin table in it, start nothing
  --check-system FILE    can this machine run FILE's set-up? (real-time permissions, kernel,
                         CPU isolation, governor, clock source, the configured devices)
  --list-plugins         list the plugins found on the search path
  --describe NAME        print a plugin's options (or "runtime" for the runtime's own tables)
  --duration SECONDS     with --config: stop by itself after SECONDS of wall time
  --allow-unsafe-config  development only: accept a config file writable by its group or by
                         others (also INSD_ALLOW_UNSAFE_CONFIG=1); refused otherwise
  --version              print the version
  --help                 this text
Plugin search path: $INSD_PLUGIN_PATH (colon-separated), then [runtime] plugin_path, then
<insd's folder>/../lib/insd/plugins.
Exit codes: 0 ok, 1 a required plugin failed while running, 2 bad command line,
3 invalid or unsafe config, or a plugin not on the search path (in the config or --describe),
4 a plugin there but refused (unsafe file, dlopen error, ABI mismatch), or that could not be
configured, 5 (--check-system) this machine cannot run the configured set-up.
Signals: SIGINT/SIGTERM stop cleanly; SIGHUP re-reads the config and swaps the estimators.
)";
}

std::optional<Options> parse(const std::vector<std::string>& args, std::string& error) {
  Options o;
  bool have_action = false;
  auto set_action = [&](Action a) {
    if (have_action && o.action != a) {
      error = "choose one of --config, --check-config, --check-system, --list-plugins, --describe, --version, --help";
      return false;
    }
    o.action = a;
    have_action = true;
    return true;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) {
        error = a + " needs a value";
        return false;
      }
      out = args[++i];
      return true;
    };
    if (a == "--config") {
      if (!set_action(Action::kRun) || !value(o.config_path)) return std::nullopt;
    } else if (a == "--check-config") {
      if (!set_action(Action::kCheckConfig) || !value(o.config_path)) return std::nullopt;
    } else if (a == "--check-system") {
      if (!set_action(Action::kCheckSystem) || !value(o.config_path)) return std::nullopt;
    } else if (a == "--list-plugins") {
      if (!set_action(Action::kListPlugins)) return std::nullopt;
    } else if (a == "--describe") {
      if (!set_action(Action::kDescribe) || !value(o.describe_name)) return std::nullopt;
    } else if (a == "--duration") {
      std::string v;
      if (!value(v)) return std::nullopt;
      double d = 0;
      const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
      if (ec != std::errc() || p != v.data() + v.size() || !std::isfinite(d) || d <= 0) {
        error = "--duration needs a positive number of seconds, got '" + v + "'";
        return std::nullopt;
      }
      o.duration_s = d;
    } else if (a == "--allow-unsafe-config") {
      o.allow_unsafe_config = true;
    } else if (a == "--version") {
      if (!set_action(Action::kVersion)) return std::nullopt;
    } else if (a == "--help" || a == "-h") {
      if (!set_action(Action::kHelp)) return std::nullopt;
    } else {
      error = "unknown argument '" + a + "'";
      return std::nullopt;
    }
  }
  if (o.duration_s > 0 && o.action != Action::kRun) {
    error = "--duration goes with --config";
    return std::nullopt;
  }
  return o;
}

}  // namespace insd::cli
