#include "insd/system/systemd_notifier.hpp"

#include <cstdlib>
#include <string>

#include <systemd/sd-daemon.h>

namespace insd::sys {

SystemdNotifier::SystemdNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && *socket != '\0';
  std::uint64_t usec = 0;
  // unset_environment = 0: the variables stay for sd_notify() and for anyone who reads them later.
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0) watchdog_interval_ns_ = static_cast<std::int64_t>(usec) * 1000;
}

void SystemdNotifier::send(const char* state) const {
  // A lost notification is not an error worth stopping for: systemd then restarts or times out
  // the unit by its own rules, which is the behaviour we want anyway.
  if (enabled_) (void)sd_notify(0, state);
}

void SystemdNotifier::ready() { send("READY=1"); }
void SystemdNotifier::stopping() { send("STOPPING=1"); }
void SystemdNotifier::reloading() { send("RELOADING=1"); }
void SystemdNotifier::watchdog() { send("WATCHDOG=1"); }

void SystemdNotifier::status(std::string_view text) {
  if (!enabled_) return;
  // One line: a newline would start a new assignment in the protocol.
  std::string message = "STATUS=";
  for (const char c : text) message.push_back(c == '\n' ? ' ' : c);
  send(message.c_str());
}

}  // namespace insd::sys
