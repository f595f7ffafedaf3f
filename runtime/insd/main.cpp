// insd: the real-time strapdown inertial navigation service.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <signal.h>
#include <time.h>

#include <spdlog/spdlog.h>

#include "cli.hpp"
#include "insd/config/describe.hpp"
#include "insd/config/service_config.hpp"
#include "insd/core/process_setup.hpp"
#include "insd/core/service.hpp"
#include "insd/loader/file_safety.hpp"
#include "insd/loader/plugin_loader.hpp"
#include "insd/system/system_check.hpp"
#include "insd/system/systemd_notifier.hpp"
#include "insd/time.hpp"

namespace {

using namespace insd;

int list_plugins(loader::PluginLoader& loader) {
  const auto found = loader.discover();
  std::printf("search path:\n");
  for (const auto& dir : loader.search_path()) std::printf("  %s\n", dir.c_str());
  std::printf("plugins:\n");
  for (const auto& p : found) {
    if (!p.error.empty())
      std::printf("  %-16s BROKEN  %s\n                   %s\n", p.name.c_str(), p.path.c_str(), p.error.c_str());
    else
      std::printf("  %-16s %-9s %-8s %s\n", p.name.c_str(), std::string(loader::kind_name(p.kind)).c_str(),
                  p.version.c_str(), p.description.c_str());
  }
  return cli::kExitOk;
}

// Exit 3 is for what a look-up or validation finds (a plugin missing from the search path among
// it), 4 for a plugin file that is there but cannot be used (unsafe, dlopen error, ABI mismatch).
// The loader's message alone does not say which: discover() lists every file on the search path
// with the reason it cannot be used, the same message load() gave.
bool refused_by_loader(loader::PluginLoader& loader, const std::string& message) {
  for (const auto& found : loader.discover()) {
    if (!found.error.empty() && found.error == message) return true;
  }
  return false;
}

int describe(loader::PluginLoader& loader, const std::string& name) {
  if (name == "runtime") {
    std::fputs(config::describe_options("[runtime]", config::runtime_options()).c_str(), stdout);
    std::fputs(config::describe_options("[[source]] (generic keys)", config::source_generic_options()).c_str(), stdout);
    std::fputs(config::describe_options("[source.calibration]", config::calibration_options()).c_str(), stdout);
    std::fputs(config::describe_options("[estimator]", config::estimator_options()).c_str(), stdout);
    std::fputs(config::describe_options("[[sink]] (generic keys)", config::sink_generic_options()).c_str(), stdout);
    return cli::kExitOk;
  }
  std::string error;
  const PluginDescriptor* d = loader.load(name, std::nullopt, error);
  if (d == nullptr) {
    std::fprintf(stderr, "insd: %s\n", error.c_str());
    return refused_by_loader(loader, error) ? cli::kExitStartFailed : cli::kExitBadConfig;
  }
  std::fputs(config::describe(*d).c_str(), stdout);
  return cli::kExitOk;
}

// The signals insd acts on. Blocked in every thread before the first one starts (the threads
// inherit the mask), and taken by the main thread alone, with sigtimedwait between the service's
// ticks: never by a worker in the middle of a cycle.
sigset_t stop_and_reload_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

// One wait of the main thread: SIGINT/SIGTERM stop the service, SIGHUP re-reads the config.
void take_signals(core::Service& service, const std::string& config_path, sys::SystemdNotifier& notifier,
                  std::int64_t max_ns) {
  const sigset_t set = stop_and_reload_signals();
  const timespec wait{static_cast<time_t>(max_ns / 1'000'000'000), static_cast<long>(max_ns % 1'000'000'000)};
  const int sig = sigtimedwait(&set, nullptr, &wait);
  if (sig == SIGINT || sig == SIGTERM) {
    spdlog::info("signal {}: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
    service.request_stop();
  } else if (sig == SIGHUP) {
    spdlog::info("signal SIGHUP: re-reading {}", config_path);
    notifier.reloading();
    service.reload(config_path);  // accepted or refused, the service runs on
    notifier.ready();
  }
}

int run(const cli::Options& opt) {
  loader::PluginLoader loader;
  if (opt.action == cli::Action::kListPlugins) return list_plugins(loader);
  if (opt.action == cli::Action::kDescribe) return describe(loader, opt.describe_name);

  // The config decides which code runs (plugin_path) and where files go: refused when others
  // could have written it, before a byte of it is read.
  const bool allow_unsafe = opt.allow_unsafe_config || loader::unsafe_config_allowed_by_env();
  if (!allow_unsafe) {
    if (const std::string unsafe = loader::check_config_file_safety(opt.config_path); !unsafe.empty()) {
      std::fprintf(stderr, "insd: %s\n", unsafe.c_str());
      return cli::kExitBadConfig;
    }
  }
  config::LoadResult loaded = config::load_service_config(opt.config_path, loader);
  if (!loaded.config) {
    std::fputs(config::format_issues(loaded.issues).c_str(), stderr);
    std::fprintf(stderr, "insd: %s is not valid (%zu problem%s); nothing was started\n", opt.config_path.c_str(),
                 loaded.issues.size(), loaded.issues.size() == 1 ? "" : "s");
    const bool refused = std::any_of(loaded.issues.begin(), loaded.issues.end(),
                                     [&](const config::Issue& i) { return refused_by_loader(loader, i.message); });
    return refused ? cli::kExitStartFailed : cli::kExitBadConfig;
  }
  if (opt.action == cli::Action::kCheckSystem) {
    const sys::SystemCheck check = sys::check_system(*loaded.config);
    std::fputs(check.report.c_str(), stdout);
    std::printf("%s\n", check.can_run ? "this machine can run the configured set-up"
                                      : "this machine cannot run the configured set-up");
    return check.can_run ? cli::kExitOk : cli::kExitSystemUnfit;
  }
  if (opt.action == cli::Action::kCheckConfig) {
    std::printf("%s: valid (%zu source(s), estimator %s, %zu sink(s))\n", opt.config_path.c_str(),
                loaded.config->sources.size(),
                loaded.config->estimator.primary.empty() ? "none" : loaded.config->estimator.primary.c_str(),
                loaded.config->sinks.size());
    return cli::kExitOk;
  }

  spdlog::set_level(spdlog::level::from_str(loaded.config->runtime.log_level));
  const sigset_t signals = stop_and_reload_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  const config::RuntimeConfig runtime = loaded.config->runtime;
  core::Service service(std::move(*loaded.config), loader);
  service.allow_unsafe_config(allow_unsafe);
  // systemd (Type=notify): READY once every plugin runs, WATCHDOG only while the pipeline is
  // healthy, fed from the main thread (the real-time thread does no socket I/O).
  sys::SystemdNotifier notifier;
  core::ServiceHooks hooks;
  if (notifier.enabled()) {
    const std::int64_t every_ns = notifier.watchdog_interval_ns() / 2;
    hooks.on_tick = [&notifier, every_ns, last = std::int64_t{0}](bool healthy) mutable {
      if (every_ns <= 0 || !healthy) return;
      const std::int64_t now = insd::monotonic_ns();
      if (now - last >= every_ns) {
        notifier.watchdog();
        last = now;
      }
    };
    hooks.on_stopping = [&notifier] { notifier.stopping(); };
  }
  hooks.wait = [&service, &opt, &notifier](std::int64_t max_ns) {
    take_signals(service, opt.config_path, notifier, max_ns);
  };
  service.set_hooks(std::move(hooks));
  if (Status st = service.build(); !st) {
    spdlog::error("{}", st.message());
    return cli::kExitStartFailed;
  }
  const core::ProcessSetup process = core::set_up_process(runtime);
  if (!process.warning.empty()) spdlog::warn("{}", process.warning);
  service.set_memory_locked(process.memory_locked);
  if (Status st = service.start(); !st) {
    spdlog::error("{}", st.message());
    return cli::kExitStartFailed;
  }
  notifier.ready();
  notifier.status(service.lockstep() ? "running (lockstep)" : "running");
  return service.run_until_stopped(opt.duration_s);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string error;
  const auto opt = cli::parse(args, error);
  if (!opt) {
    std::fprintf(stderr, "insd: %s\n%s", error.c_str(), cli::usage());
    return cli::kExitUsage;
  }
  switch (opt->action) {
    case cli::Action::kHelp:
      std::fputs(cli::usage(), stdout);
      return cli::kExitOk;
    case cli::Action::kVersion:
      std::printf("insd %s (plugin ABI %u)\n", INSD_VERSION, insd::kPluginAbiVersion);
      return cli::kExitOk;
    default:
      break;
  }
  try {
    return run(*opt);
  } catch (const std::exception& e) {
    spdlog::critical("insd: {}", e.what());
    return insd::cli::kExitRuntimeError;
  }
}
